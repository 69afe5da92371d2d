// Placeholder entry point until the commands land (replaced by the inspect/simulate/compare CLI).
int main() { return 0; }
