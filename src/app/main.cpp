// biped command-line front end (placeholder until the commands land).
#include <cstdio>
#include "biped/version.hpp"
int main() { std::printf("biped %s (%s)\n", biped::kVersion, biped::kGitCommit); return 0; }
