#include "operators/io/jsonl_sink.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>

namespace fovea::ops {

using ordered_json = nlohmann::ordered_json;

// Held by shared_ptr: a bus handler may still run while the node unsubscribes.
class JsonlSink::LineWriter {
 public:
  void open(const std::string& path) {
    std::lock_guard lock(mu_);
    file_.close();
    if (path == "-") {
      out_ = &std::cout;
      return;
    }
    const std::filesystem::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
    if (ec) throw ConfigError("io.jsonl_sink: cannot create folder " + p.parent_path().string() + ": " + ec.message());
    file_.open(p, std::ios::out | std::ios::trunc);
    if (!file_) throw ConfigError("io.jsonl_sink: cannot open " + path + " for writing");
    out_ = &file_;
  }
  void close() {
    std::lock_guard lock(mu_);
    file_.close();
    out_ = nullptr;
  }
  void write(const ordered_json& line) {
    const std::string text = line.dump();
    std::lock_guard lock(mu_);
    if (!out_) return;
    // Every sink on "-" shares std::cout: one process-wide lock keeps their lines whole.
    std::unique_lock<std::mutex> stdout_lock;
    if (out_ == &std::cout) stdout_lock = std::unique_lock(stdout_mutex());
    *out_ << text << '\n';
    out_->flush();
  }

 private:
  static std::mutex& stdout_mutex() {
    static std::mutex m;
    return m;
  }
  std::mutex mu_;
  std::ofstream file_;
  std::ostream* out_ = nullptr;
};

NodeSpec JsonlSink::spec() {
  auto b = SpecBuilder("io.jsonl_sink", "Records packets and events as JSON lines.")
               .input(kIn, "in", InputMode::trigger, "packets to record", true)
               .input(kIn2, "in2", InputMode::trigger, "more packets to record", true)
               .input(kIn3, "in3", InputMode::trigger, "more packets to record", true)
               .input(kIn4, "in4", InputMode::trigger, "more packets to record", true)
               .path("path", "-", "file to write; \"-\" is standard output");
  b.param({"events", ParamType::string_list, json::array({"*"}), {}, {}, {},
           "names of events to record ('*' matches any run of characters); [] records none", false});
  return b;
}

JsonlSink::JsonlSink() : writer_(std::make_shared<LineWriter>()) {}
JsonlSink::~JsonlSink() { deactivate(); }

void JsonlSink::configure(const Params& p) {
  event_patterns_ = p.get<std::vector<std::string>>("events");
  writer_->open(p.get<std::string>("path"));
}

void JsonlSink::activate() {
  EventBus* bus = env().bus;
  if (!bus || event_patterns_.empty() || subscription_ != 0) return;
  subscription_ = bus->subscribe(event_patterns_, {}, [writer = writer_](const Event& e) {
    ordered_json line;
    line["event"] = e.name;
    line["node"] = e.node;
    line["seq"] = e.seq;
    line["epoch"] = e.epoch;
    line["stamp"] = e.stamp;
    line["payload"] = e.payload;
    writer->write(line);
  });
}

void JsonlSink::deactivate() {
  if (subscription_ != 0 && env().bus) env().bus->unsubscribe(subscription_);
  subscription_ = 0;
}

void JsonlSink::finalize() {
  deactivate();
  writer_->close();
}

void JsonlSink::process(Context& ctx) {
  for (size_t i = 0; i < ctx.input_count(); ++i) {
    const Packet& p = ctx.packet(static_cast<int>(i));
    if (!p) continue;
    const WaveMeta& m = p.meta();
    const Origin* origin = p.origin();
    ordered_json line;
    line["node"] = origin ? origin->node : std::string();
    line["port"] = origin ? origin->port : std::string();
    line["source"] = m.source;
    line["seq"] = m.seq;
    line["stamp"] = m.stamp;
    line["epoch"] = m.epoch;
    line["type"] = p.type().name;
    line["value"] = p.value_json();
    if (!m.pose.empty()) line["pose"] = to_json(m.pose);
    writer_->write(line);
  }
}

}  // namespace fovea::ops
