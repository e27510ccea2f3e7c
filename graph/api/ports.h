#pragma once
// Typed port handles. A node declares each port once, as a handle that holds
// its name and, in its C++ type, its value type; it declares the port with
// the handle (NodeSpec::input/output) and reads and writes it with the handle
// (ComputeContext::in/has/out/append_frame). The port's type name is the value
// class's kType, the same constant its FURROW_VALUE_TYPE registration gives,
// so a port is never declared as one type and read as another, and writing a
// value of the wrong type to an output does not compile.
//
//   class ScaleNode final : public furrow::Node {
//     static constexpr furrow::In<furrow::FloatMap> kMap{"map"};
//     static constexpr furrow::OptionalIn<furrow::FloatMap> kMask{"mask"};
//     static constexpr furrow::Out<furrow::FloatMap> kScaled{"map"};
//
//    public:
//     static furrow::NodeSpec describe() {
//       return furrow::NodeSpec("map.scale", "1", "Multiplies every texel by a factor.")
//           .input(kMap, "map to scale")
//           .input(kMask, "texels to leave alone")   // optional: the handle says so
//           .output(kScaled, "scaled map");
//     }
//     void compute(furrow::ComputeContext& ctx) const override {
//       auto out = std::make_shared<furrow::FloatMap>(*ctx.in(kMap));   // shared_ptr<const FloatMap>
//       if (ctx.has(kMask)) { ... ctx.in(kMask) ... }                     // null when unconnected
//       ctx.out(kScaled, std::move(out));
//     }
//   };
//
// Sequences: In<Seq<Mesh>> declares "seq<mesh>" and reads the Sequence (its
// frames with seq->item<Mesh>(i)); Out<Seq<FloatMap>> takes a Sequence, or
// frames one at a time through ctx.append_frame(handle, map). Any<>: a port
// of any type ("any"), read as a Value.
#include <memory>
#include <string>

namespace furrow {

struct Value;
struct Sequence;

template <class T>
struct Seq {};  // a seq<T> port
struct AnyValue {};  // a port of any value type

// The C++ value a port of handle type T holds, and its registered type name.
template <class T>
struct PortValue {
  using type = T;
  static std::string name() { return T::kType; }
};
template <class T>
struct PortValue<Seq<T>> {
  using type = Sequence;
  static std::string name() { return "seq<" + PortValue<T>::name() + ">"; }
};
template <>
struct PortValue<AnyValue> {
  using type = Value;
  static std::string name() { return "any"; }
};

template <class T>
struct In {
  const char* name;
};
// An input the graph may leave unconnected: ComputeContext::in gives null then.
template <class T>
struct OptionalIn {
  const char* name;
};
template <class T>
struct Out {
  const char* name;
};

}  // namespace furrow
