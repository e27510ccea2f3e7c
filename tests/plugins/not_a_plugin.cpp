// A shared library without Furrow's entry points.
extern "C" int some_function() { return 42; }
