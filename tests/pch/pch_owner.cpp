// The owner of the tests' precompiled header (tests/CMakeLists.txt, target fovea_test_pch): CMake builds
// a header once per target, so one target builds it and every suite reuses it. No tests here.
int main() { return 0; }
