// line 1
// line 2
float broken() {
    return undefined_symbol_here;
}
