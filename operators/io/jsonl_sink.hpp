#pragma once
// io.jsonl_sink — records packets and events as JSON lines (DESIGN §13), one object per line.
//
// Inputs:   in, in2, in3, in4 (any, trigger, optional)  packets to record, in port order
// Outputs:  none (sink)
// Params:   path   (path, default "-")  file to write; "-" is standard output. Relative to the
//                                       graph file; missing parent folders are created; an
//                                       existing file is replaced.
//           events (string_list, default ["*"])  names of events to record ('*' matches any run
//                                       of characters); [] records none
// Events:   none
//
// A packet line: {"node", "port", "source", "seq", "stamp", "epoch", "type", "value"} in that
// order, where node/port name the producer ("" when unknown) and value is the port type's JSON
// form; "pose" follows when the frame has a capture pose. An event line:
// {"event", "node", "seq", "epoch", "stamp", "payload"}. Events arrive from the engine's bus on
// the publisher's thread; lines never interleave and each is flushed when written.

#include <memory>
#include <string>
#include <vector>

#include "engine/node.hpp"

namespace fovea::ops {

class JsonlSink final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr In<AnyPacket> kIn2{1};
  static constexpr In<AnyPacket> kIn3{2};
  static constexpr In<AnyPacket> kIn4{3};
  static NodeSpec spec();

  JsonlSink();
  ~JsonlSink() override;
  void configure(const Params& p) override;
  void activate() override;
  void deactivate() override;
  void finalize() override;
  void process(Context& ctx) override;

 private:
  class LineWriter;  // the output stream and its mutex, shared with the bus subscription
  std::shared_ptr<LineWriter> writer_;
  std::vector<std::string> event_patterns_;
  int subscription_ = 0;  // 0: not subscribed
};

}  // namespace fovea::ops
