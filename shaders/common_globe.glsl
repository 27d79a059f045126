// Colours of the globe layers (linear RGB).

// A hypsometric ramp: ocean depths in blues, lowlands green, highlands brown, peaks white.
vec3 hypsometric(float metres) {
    if (metres < 0.0) {
        float t = clamp(-metres / 6000.0, 0.0, 1.0);
        return mix(vec3(0.10, 0.28, 0.50), vec3(0.012, 0.04, 0.12), sqrt(t));
    }
    const float h[5] = float[](0.0, 300.0, 1000.0, 2500.0, 5000.0);
    const vec3 c[5] = vec3[](vec3(0.12, 0.30, 0.10), vec3(0.30, 0.42, 0.14), vec3(0.45, 0.36, 0.18),
                             vec3(0.40, 0.30, 0.24), vec3(0.90, 0.90, 0.92));
    for (int i = 1; i < 5; ++i) {
        if (metres < h[i]) return mix(c[i - 1], c[i], (metres - h[i - 1]) / (h[i] - h[i - 1]));
    }
    return c[4];
}
