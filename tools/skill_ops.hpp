#pragma once
// The control socket's skill.* operations (DESIGN §8: "skill activation"): `fovea serve
// --skills DIR` declares the skills of DIR on a skill server whose base is the served graph.
//   skill.list                              → [{name, server, arguments, events, behaviour}]
//   skill.activate {skill, args?}           → {activation, epoch, diff}
//   skill.deactivate {activation}           → {epoch, diff}
//   skill.active                            → [activation numbers]
// Skill events reach subscribers as engine events with node "skills" (docs/skill-server.md).

#include "engine/control_server.hpp"
#include "sequencer/skill_catalog.hpp"
#include "skills/skill_server.hpp"

namespace fovea::cli {

void add_skill_ops(control::ControlServer& server, skills::SkillServer& skills, const seq::SkillCatalog& catalog);

}  // namespace fovea::cli
