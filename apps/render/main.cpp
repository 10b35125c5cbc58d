// mlt-render: being built (issue 2).
int main() { return 1; }
