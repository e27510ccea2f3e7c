// A shared library without Furrow's mark or entry points. Its constructor
// leaves a file where $FURROW_TEST_CONSTRUCTOR_RAN says: the loader must
// refuse it without running it.
#include <cstdio>
#include <cstdlib>

extern "C" int some_function() { return 42; }

__attribute__((constructor)) static void announce() {
  if (const char* f = std::getenv("FURROW_TEST_CONSTRUCTOR_RAN"))
    if (FILE* out = std::fopen(f, "w")) std::fclose(out);
}
