#include "engine/node.hpp"

namespace fovea {

const char* to_string(Lifecycle s) {
  switch (s) {
    case Lifecycle::created: return "created";
    case Lifecycle::configured: return "configured";
    case Lifecycle::active: return "active";
    case Lifecycle::inactive: return "inactive";
    case Lifecycle::finalized: return "finalized";
    case Lifecycle::error: return "error";
  }
  return "error";
}

const json& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::out_of_range("no parameter '" + name + "'");
  return *it;
}

void Context::emit(std::string name, json payload) {
  if (!events_) return;
  Event e;
  e.name = std::move(name);
  e.seq = meta_ ? meta_->seq : 0;
  e.epoch = meta_ ? meta_->epoch : 0;
  e.stamp = meta_ ? meta_->stamp : now_;
  e.payload = std::move(payload);
  events_->push_back(std::move(e));  // the runtime fills `node` and publishes in wave order
}

std::string Context::wrong_type(int index, const Packet& p) const {
  const PortSpec& port = spec_->inputs[static_cast<size_t>(index)];
  std::string from = p.origin() ? " from " + p.origin()->node + "." + p.origin()->port : "";
  return "input " + port.name + " takes " + port.type + " but received a " + p.type().name + " packet" + from;
}

void Context::set_pose(const Pose& pose) {
  auto m = std::make_shared<WaveMeta>(*meta_);
  m->pose = pose;
  meta_ = std::move(m);
}

}  // namespace fovea
