#pragma once
// Registers every built-in node type into the registry. Call once at start-up
// (the runner and the tests do).
namespace furrow {
class Registry;
void register_builtin_nodes(Registry& r);
// Registry::global() with built-in nodes registered (idempotent).
Registry& builtin_registry();
}  // namespace furrow
