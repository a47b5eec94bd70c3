#pragma once
// Packets: immutable, reference-counted values with the metadata of the wave that made them
// (DESIGN §2). Fan-out shares a packet; nothing copies its value.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <typeinfo>

#include <nlohmann/json.hpp>

namespace fovea {

using json = nlohmann::json;

// Capture pose of a camera frame: PTU pan/tilt (rad) and base pose on the floor (m, rad, REP 103).
struct Pose {
  std::optional<double> pan, tilt;           // empty when no PTU state was known at capture
  std::optional<double> x, y, heading;       // empty when no base pose was known at capture
  bool empty() const { return !pan && !tilt && !x && !y && !heading; }
};
json to_json(const Pose& pose);

// Metadata of one wave, shared by every packet the wave produces.
struct WaveMeta {
  std::string source;   // node id of the source that started the wave
  int64_t seq = 0;      // frame number of that source
  double stamp = 0;     // capture time on the engine clock (s)
  uint64_t epoch = 0;   // graph revision that produced the wave
  Pose pose;            // capture pose (empty when unknown)
};
using MetaPtr = std::shared_ptr<const WaveMeta>;

struct PortType;  // engine/types.hpp

// The node and output port that produced a packet (io.jsonl_sink names them). Owned by the
// runtime or harness for as long as packets live; forwarding keeps the original producer.
struct Origin {
  std::string node;
  std::string port;
};

// Type-erased immutable body; PacketOf<T> holds the value in the same allocation.
struct PacketBody {
  PacketBody(MetaPtr m, const PortType* t, const Origin* o) : meta(std::move(m)), type(t), origin(o) {}
  virtual ~PacketBody() = default;
  PacketBody(const PacketBody&) = delete;
  PacketBody& operator=(const PacketBody&) = delete;
  virtual const void* data() const = 0;
  virtual const std::type_info& cpp_type() const = 0;
  MetaPtr meta;
  const PortType* type;
  const Origin* origin;  // may be null (packets made outside a graph)
};

template <class T>
struct PacketOf final : PacketBody {
  PacketOf(MetaPtr m, const PortType* t, const Origin* o, T v) : PacketBody(std::move(m), t, o), value(std::move(v)) {}
  const void* data() const override { return &value; }
  const std::type_info& cpp_type() const override { return typeid(T); }
  T value;
};

template <class T>
struct PortTraits;  // specialised in engine/types.hpp: static const PortType& type();

class Packet {
 public:
  Packet() = default;

  template <class T>
  static Packet make(MetaPtr meta, T value, const Origin* origin = nullptr) {
    Packet p;
    p.body_ = std::make_shared<PacketOf<T>>(std::move(meta), &PortTraits<T>::type(), origin, std::move(value));
    return p;
  }

  explicit operator bool() const { return body_ != nullptr; }
  // Tells two packets apart without looking at values (command deadlines: is this one fresh?).
  const void* identity() const { return body_.get(); }
  const WaveMeta& meta() const { return *body_->meta; }
  const MetaPtr& meta_ptr() const { return body_->meta; }
  const PortType& type() const { return *body_->type; }
  const Origin* origin() const { return body_->origin; }

  // The value as T; throws std::bad_cast when the packet holds another C++ type.
  template <class T>
  const T& as() const {
    if (body_->cpp_type() != typeid(T)) throw std::bad_cast();
    return *static_cast<const T*>(body_->data());
  }
  template <class T>
  const T* try_as() const {
    if (!body_ || body_->cpp_type() != typeid(T)) return nullptr;
    return static_cast<const T*>(body_->data());
  }
  const void* data() const { return body_->data(); }

  // JSON form of the value (engine/types.hpp: every port type has one).
  json value_json() const;

  long use_count() const { return body_.use_count(); }

 private:
  std::shared_ptr<const PacketBody> body_;
};

}  // namespace fovea
