#pragma once
// Orders people say to the robot (DESIGN §10): the text of each `speech.heard` event (hw.speech:
// a recogniser, speech.script, or `fovea ctl param.set speech heard "..."`) is read as an order
// (orders.hpp) and added to the agenda. One that does not parse, or asks for something the robot
// has no task net for, is answered aloud, by an agenda entry (say "Sorry, ...") when the `say`
// skill is declared, and is logged either way; nothing else changes.
//
// Call it with the events of a step, before Agenda::step gets them, so an order starts in the
// step that hears it; the step still traces the speech.heard event (a `wait-for` may match it).

#include <string>
#include <vector>

#include "sequencer/agenda.hpp"

namespace fovea::seq {

struct SpokenOrder {
  std::string text;   // as heard
  std::string entry;  // the order as an agenda entry, when it parsed
  int task = 0;       // the agenda entry it became; 0 when it did not
  std::string error;  // why not ("" when it became an entry)
  std::string answer_entry;
  int answer = 0;  // the (say ...) entry that tells the person why not; 0 = none
};

std::vector<SpokenOrder> add_spoken_orders(Agenda& agenda, const std::vector<AgendaEvent>& events);

}  // namespace fovea::seq
