#pragma once
// Registers the domain value types (this library's FURROW_VALUE_TYPEs) into a
// registry. The built-in nodes call it at start-up (register_builtin_nodes);
// a program on the engine and these values alone calls it itself.
namespace furrow {
class Registry;
void register_domain_value_types(Registry& r);
}  // namespace furrow
