// The dustwake command (placeholder while the runner is written).
#include <iostream>
int main() { std::cout << "dustwake\n"; return 0; }
