// The control protocol's wire format without a runtime: request parsing and its error codes,
// typed arguments, reply and event encoding, line framing with the size limit, the event queue,
// and `fovea ctl`'s positional words.
#include <gtest/gtest.h>

#include <string>

#include "engine/control_client.hpp"
#include "engine/control_protocol.hpp"
#include "engine/control_session.hpp"

namespace fovea::control {
namespace {

ControlError parse_error_of(std::string_view line) {
  ParseResult r = parse_request(line);
  EXPECT_FALSE(r.request) << line;
  return r.error.value_or(ControlError(Code::internal, "parsed"));
}

TEST(ControlProtocol, ParsesAWholeRequest) {
  ParseResult r = parse_request(R"({"id": 7, "op": "param.get", "args": {"node": "seg", "param": "colors"}})");
  ASSERT_TRUE(r.request);
  EXPECT_EQ(r.request->id, 7);
  EXPECT_EQ(r.request->op, "param.get");
  EXPECT_EQ(r.request->args.at("node"), "seg");
}

TEST(ControlProtocol, IdAndArgsAreOptional) {
  ParseResult r = parse_request(R"({"op": "hello"})");
  ASSERT_TRUE(r.request);
  EXPECT_TRUE(r.request->id.is_null());
  EXPECT_TRUE(r.request->args.is_object());
  ParseResult s = parse_request(R"({"id": "a-string", "op": "hello", "args": null})");
  ASSERT_TRUE(s.request);
  EXPECT_EQ(s.request->id, "a-string");
}

TEST(ControlProtocol, TextThatIsNotJsonIsAParseErrorWithANullId) {
  for (std::string_view bad : {R"({"id": 1, "op": "hel)", "{", "\x01\x02\xff\xfe", "nul", R"({"id": 1,})"}) {
    ParseResult r = parse_request(bad);
    ASSERT_FALSE(r.request) << bad;
    EXPECT_EQ(r.error->code, Code::parse_error) << bad;
    EXPECT_TRUE(r.id.is_null());
  }
}

TEST(ControlProtocol, DeepNestingIsRefusedBeforeItBecomesADocument) {
  std::string deep(100000, '[');
  EXPECT_EQ(parse_error_of(deep).code, Code::parse_error);
  std::string ok = R"({"op": "tx", "args": {"edits": [[[[1]]]]}})";
  EXPECT_TRUE(parse_request(ok).request);
  // Brackets inside strings do not count.
  std::string in_string = R"({"op": "x", "args": {"s": ")" + std::string(1000, '[') + R"("}})";
  EXPECT_TRUE(parse_request(in_string).request);
}

TEST(ControlProtocol, JsonThatIsNotARequestIsABadRequestUnderItsId) {
  EXPECT_EQ(parse_error_of("[1, 2]").code, Code::bad_request);
  EXPECT_EQ(parse_error_of("42").code, Code::bad_request);
  ParseResult no_op = parse_request(R"({"id": 3})");
  EXPECT_EQ(no_op.error->code, Code::bad_request);
  EXPECT_EQ(no_op.error->path, "/op");
  EXPECT_EQ(no_op.id, 3);
  ParseResult op_type = parse_request(R"({"id": 4, "op": 12})");
  EXPECT_EQ(op_type.error->path, "/op");
  EXPECT_EQ(op_type.id, 4);
  EXPECT_EQ(parse_error_of(R"({"op": "hello", "args": [1]})").path, "/args");
  EXPECT_EQ(parse_error_of(R"({"op": "hello", "id": {"a": 1}})").path, "/id");
  EXPECT_EQ(parse_error_of(R"({"op": "hello", "extra": 1})").path, "/extra");
}

TEST(ControlProtocol, DuplicateKeysAreRefusedWithTheirPointer) {
  ParseResult r = parse_request(R"({"id": 5, "op": "param.set", "args": {"value": 1, "value": 2}})");
  ASSERT_FALSE(r.request);
  EXPECT_EQ(r.error->code, Code::bad_request);
  EXPECT_EQ(r.error->path, "/args/value");
  EXPECT_EQ(r.id, 5);
}

TEST(ControlProtocol, RepliesAndEventsHaveTheEnvelopeOfDesign8) {
  EXPECT_EQ(ok_reply(1, {{"x", 1}}), json::parse(R"({"id": 1, "ok": true, "result": {"x": 1}})"));
  json err = error_reply("a", Code::not_found, "no node \"x\"", "/args/node");
  EXPECT_EQ(err, json::parse(R"({"id": "a", "ok": false,
                                 "error": {"code": "not_found", "message": "no node \"x\"", "path": "/args/node"}})"));
  EXPECT_FALSE(error_reply(nullptr, Code::parse_error, "bad").at("error").contains("path"));
  Event e;
  e.name = "object.found";
  e.node = "classify";
  e.seq = 12;
  e.epoch = 3;
  e.stamp = 0.5;
  e.payload = {{"id", 4}};
  json m = event_message(e);
  EXPECT_EQ(m.at("event"), "object.found");
  EXPECT_FALSE(m.contains("id"));
  for (const char* k : {"node", "seq", "epoch", "stamp", "payload"}) EXPECT_TRUE(m.contains(k)) << k;
}

TEST(ControlProtocol, EncodedLinesAreOneLineAndSurviveInvalidUtf8) {
  json m = {{"message", std::string("bad \xff byte\nand a newline")}};
  std::string line = encode_line(m);
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  EXPECT_TRUE(json::accept(line));
}

TEST(ControlProtocol, EveryCodeHasItsDesignName) {
  for (const char* name : {"parse_error", "bad_request", "unknown_op", "not_found", "invalid_graph", "conflict",
                           "forbidden", "too_large", "unauthorized", "internal"})
    EXPECT_STREQ(to_string(code_from_string(name)), name);
  EXPECT_EQ(code_from_string("no such code"), Code::internal);
}

TEST(ControlArgs, WrongTypesAndMissingArgumentsNameTheArgument) {
  json j = {{"node", 3}, {"flag", "yes"}, {"n", 1.5}, {"list", {"a", 2}}, {"empty", ""}};
  Args a(j);
  auto code_and_path = [](auto fn) {
    try {
      fn();
    } catch (const ControlError& e) {
      return std::string(to_string(e.code)) + " " + e.path;
    }
    return std::string("no error");
  };
  EXPECT_EQ(code_and_path([&] { (void)a.string("node"); }), "bad_request /args/node");
  EXPECT_EQ(code_and_path([&] { (void)a.string("missing"); }), "bad_request /args/missing");
  EXPECT_EQ(code_and_path([&] { (void)a.string("empty"); }), "bad_request /args/empty");
  EXPECT_EQ(code_and_path([&] { (void)a.flag("flag"); }), "bad_request /args/flag");
  EXPECT_EQ(code_and_path([&] { (void)a.integer("n", 0, 0, 10); }), "bad_request /args/n");
  EXPECT_EQ(code_and_path([&] { (void)a.strings("list"); }), "bad_request /args/list/1");
  EXPECT_EQ(code_and_path([&] { a.only({"node", "flag", "n", "list"}); }), "bad_request /args/empty");
  json k = {{"waves", 20}, {"patterns", "object.*"}};
  Args b(k);
  EXPECT_EQ(code_and_path([&] { (void)b.integer("waves", 1, 1, 10); }), "bad_request /args/waves");
  EXPECT_EQ(b.integer("absent", 1, 1, 10), 1);
  EXPECT_EQ(b.strings("patterns"), std::vector<std::string>{"object.*"});
  EXPECT_TRUE(b.strings("nodes").empty());
}

// ---- line framing ----

struct Framed {
  std::vector<std::string> lines;
  int too_long = 0;
  LineFramer::Handlers handlers() {
    return {[this](std::string_view l) { lines.emplace_back(l); }, [this] { ++too_long; }};
  }
};

TEST(ControlFraming, SplitsLinesAcrossChunksAndDropsCarriageReturns) {
  LineFramer f(100);
  Framed out;
  auto h = out.handlers();
  f.feed("{\"op\":", h);
  f.feed("\"hello\"}\r\n{\"op\":\"x\"}\n{\"par", h);
  ASSERT_EQ(out.lines.size(), 2u);
  EXPECT_EQ(out.lines[0], "{\"op\":\"hello\"}");
  EXPECT_EQ(out.lines[1], "{\"op\":\"x\"}");
  EXPECT_EQ(f.buffered(), 5u);
  f.finish(h);  // end of stream: the unterminated last line still counts
  ASSERT_EQ(out.lines.size(), 3u);
  EXPECT_EQ(out.lines[2], "{\"par");
}

TEST(ControlFraming, AnOverlongLineIsReportedOnceAndTheRestOfItSkipped) {
  LineFramer f(10);
  Framed out;
  auto h = out.handlers();
  f.feed("0123456789\n", h);  // exactly the limit: a line
  f.feed("0123456789A", h);   // one over: too long, reported now
  EXPECT_EQ(out.too_long, 1);
  EXPECT_TRUE(f.discarding());
  EXPECT_EQ(f.buffered(), 0u);
  for (int i = 0; i < 100; ++i) f.feed(std::string(1000, 'x'), h);  // memory stays bounded
  EXPECT_EQ(f.buffered(), 0u);
  f.feed("yyy\nnext\n", h);
  EXPECT_EQ(out.too_long, 1);
  ASSERT_EQ(out.lines.size(), 2u);
  EXPECT_EQ(out.lines[1], "next");
  f.feed(std::string(20, 'z') + "\nafter\n", h);  // too long within one chunk
  EXPECT_EQ(out.too_long, 2);
  EXPECT_EQ(out.lines.back(), "after");
}

// ---- event queue ----

TEST(ControlEventQueue, DropsTheOldestWhenFullAndCountsTheDrops) {
  int wakes = 0;
  EventQueue q(3, [&] { ++wakes; });
  for (int i = 0; i < 5; ++i) {
    Event e;
    e.name = "tick";
    e.seq = i;
    q.push(e);
  }
  EXPECT_EQ(wakes, 1);  // one wake until the socket thread drains
  std::deque<Event> out;
  EXPECT_EQ(q.take(out), 2);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.front().seq, 2);
  EXPECT_EQ(q.dropped_total(), 2);
  q.push(Event{});
  EXPECT_EQ(wakes, 2);
  q.close();
  q.push(Event{});
  EXPECT_EQ(wakes, 2);
  out.clear();
  EXPECT_EQ(q.take(out), 0);
  EXPECT_TRUE(out.empty());
}

// ---- fovea ctl's positional words ----

TEST(ControlCtlWords, MapPositionalWordsToArgs) {
  EXPECT_EQ(args_from_words("param.set", {"seg", "colors", R"(["red"])"}),
            json::parse(R"({"node": "seg", "param": "colors", "value": ["red"]})"));
  EXPECT_EQ(args_from_words("param.set", {"gray", "to", "gray"}).at("value"), "gray");
  EXPECT_EQ(args_from_words("param.get", {"seg"}), json::parse(R"({"node": "seg"})"));
  EXPECT_EQ(args_from_words("edge.connect", {"a.out", "b.in"}), json::parse(R"({"from": "a.out", "to": "b.in"})"));
  EXPECT_EQ(args_from_words("node.add", {"g2", "color.convert", R"({"to": "gray"})"}).at("params").at("to"), "gray");
  EXPECT_EQ(args_from_words("events.subscribe", {"object.*", "node.error"}).at("patterns").size(), 2u);
  EXPECT_EQ(args_from_words("engine.step", {"5"}).at("waves"), 5);
  EXPECT_EQ(args_from_words("stats.get", {}), json::object());
  EXPECT_THROW(args_from_words("param.set", {"seg"}), std::invalid_argument);
  EXPECT_THROW(args_from_words("node.remove", {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(args_from_words("no.such.op", {"a"}), std::invalid_argument);
  EXPECT_FALSE(positional_usage().empty());
}

}  // namespace
}  // namespace fovea::control
