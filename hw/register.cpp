#include "hw/register.hpp"

#include "hw/base_node.hpp"
#include "hw/laser_node.hpp"
#include "hw/motion/motion_control_node.hpp"
#include "hw/ptu_node.hpp"
#include "hw/sim/camera_node.hpp"
#include "hw/speech/speech_node.hpp"
#include "hw/speech/speech_script.hpp"
#include "hw/speech/speech_sentence.hpp"

namespace fovea {

void register_hw_nodes(Registry& registry) {
  registry.add<sim::SimCamera>();      // sim.camera
  registry.add<hw::Ptu>();             // hw.ptu
  registry.add<hw::Base>();            // hw.base
  registry.add<hw::Laser>();           // hw.laser
  registry.add<hw::MotionControl>();   // motion.control
  registry.add<hw::Speech>();          // hw.speech
  registry.add<hw::SpeechScript>();    // speech.script
  registry.add<hw::SpeechSentence>();  // speech.sentence
}

}  // namespace fovea
