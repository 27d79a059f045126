#version 450 core
// Entry/exit pass: depth only (the nearest front face, or the farthest back face); the ray
// caster turns the depth into the ray's parameter.
void main() {}
