// The translation unit that builds the test programs' precompiled header (tests/CMakeLists.txt,
// fetire_test_pch): Catch2 and Eigen's core, dense geometry and sparse modules, which every
// test parses. It compiles nothing of its own.
