#include "tests/support/harness.hpp"

#include <stdexcept>

#include "engine/params.hpp"

namespace fovea::testing {

NodeHarness::NodeHarness(const Registry& registry, const std::string& type, json params,
                         std::filesystem::path base_dir)
    : spec_(registry.find(type)), base_dir_(std::move(base_dir)) {
  if (!spec_) throw std::invalid_argument("unknown node type " + type);
  Diagnostics errors;
  params_ = complete_params(*spec_, params, base_dir_, "", "/params", errors);
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += format(e) + "\n";
    throw std::invalid_argument(all);
  }
  node_ = registry.create(type);
  node_->attach({"node", &clock_, &bus_, base_dir_});
  inputs_.resize(spec_->inputs.size());
  outputs_.resize(spec_->outputs.size());
  for (const auto& o : spec_->outputs) origins_.push_back({"node", o.name});
  node_->configure(Params(params_));
  node_->activate();
}

NodeHarness::~NodeHarness() {
  if (node_) {
    node_->deactivate();
    node_->finalize();
  }
}

MetaPtr NodeHarness::next_meta() const {
  auto m = std::make_shared<WaveMeta>();
  m->source = "harness";
  m->seq = seq_;
  m->stamp = clock_.now();
  m->epoch = 1;
  return m;
}

void NodeHarness::push_packet(const std::string& input, Packet p) {
  int i = spec_->input_index(input);
  if (i < 0) throw std::invalid_argument(spec_->type + " has no input '" + input + "'");
  inputs_[static_cast<size_t>(i)] = std::move(p);
}

void NodeHarness::clear_input(const std::string& input) {
  int i = spec_->input_index(input);
  if (i < 0) throw std::invalid_argument(spec_->type + " has no input '" + input + "'");
  inputs_[static_cast<size_t>(i)] = Packet();
}

bool NodeHarness::step() {
  for (auto& o : outputs_) o = Packet();
  last_events_.clear();
  error_.clear();
  Context ctx(*spec_, inputs_, outputs_, next_meta(), &last_events_, clock_.now(), origins_.data());
  bool ok = true;
  try {
    node_->process(ctx);
  } catch (const std::exception& e) {
    error_ = e.what();
    ok = false;
  }
  eos_ = ctx.eos();
  for (auto& e : last_events_) {
    e.node = "node";
    all_events_.push_back(e);
  }
  for (size_t i = 0; i < spec_->inputs.size(); ++i)
    if (spec_->inputs[i].mode == InputMode::trigger) inputs_[i] = Packet();
  ++seq_;
  return ok;
}

int NodeHarness::run_source(int max) {
  int produced = 0;
  for (int i = 0; i < max && !eos_; ++i) {
    if (!step()) throw std::runtime_error(error_);
    bool any = false;
    for (const auto& o : outputs_) any = any || static_cast<bool>(o);
    produced += any ? 1 : 0;
  }
  return produced;
}

const Packet& NodeHarness::output(const std::string& port) const {
  int i = spec_->output_index(port);
  if (i < 0) throw std::invalid_argument(spec_->type + " has no output '" + port + "'");
  return outputs_[static_cast<size_t>(i)];
}

void NodeHarness::set_param(const std::string& name, json value) {
  const ParamSpec* p = spec_->param(name);
  if (!p) throw std::invalid_argument(spec_->type + " has no parameter '" + name + "'");
  if (auto why = check_param_value(*p, value); !why.empty()) throw std::invalid_argument(name + ": " + why);
  params_[name] = p->type == ParamType::path ? json(resolve_path(value.get<std::string>(), base_dir_)) : value;
  node_->update(Params(params_));
}

}  // namespace fovea::testing
