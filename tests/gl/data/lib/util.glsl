// shared helper; included twice below to check include-once
#include "../lib/util_inner.glsl"
float helper() { return inner(); }
