#include "sequencer/spoken_orders.hpp"

#include <spdlog/spdlog.h>

#include "sequencer/orders.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq {

namespace {

SExpr string_atom(std::string text) {
  SExpr s;
  s.kind = SExpr::Kind::string;
  s.text = std::move(text);
  return s;
}

}  // namespace

std::vector<SpokenOrder> add_spoken_orders(Agenda& agenda, const std::vector<AgendaEvent>& events) {
  std::vector<SpokenOrder> out;
  for (const AgendaEvent& e : events) {
    if (e.name != kSpeechHeard || e.call != 0) continue;  // as the bridge passes it on: from the robot
    SpokenOrder o;
    o.text = e.payload.contains("text") && e.payload["text"].is_string() ? e.payload["text"].get<std::string>() : "";
    try {
      const SExpr entry = parse_order(o.text).entry;
      o.entry = entry.str();
      o.task = agenda.add(entry);
    } catch (const OrderError& x) {
      o.error = x.what();
    } catch (const SyntaxError& x) {  // it parsed, but no task net of that name is loaded
      o.error = x.message();
    }
    if (!o.error.empty()) {
      spdlog::warn("heard \"{}\": not an order: {}", o.text, o.error);
      try {
        const SExpr say = list({symbol("say"), string_atom("Sorry, I did not understand: " + o.error)});
        o.answer_entry = say.str();
        o.answer = agenda.add(say);
      } catch (const SyntaxError&) {
        // no `say` skill declared: the log line is the only answer
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace fovea::seq
