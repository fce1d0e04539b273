// test_public_headers_alone: that every public header compiled alone is the test; running only
// confirms the binary linked.
int main() { return 0; }
