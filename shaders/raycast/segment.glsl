// The adaptive march's segment: a linear run of values composited at once (volume_raycast.frag).

// Adds a segment `voxels` voxel lengths long whose value and validity run linearly from front
// to back (classifyIndex() results): where one end is missing, only the part up to where the
// validity falls through ½ counts, as for a sample. Only the part whose value lies in
// the transfer function's range counts. Pre-integrated: the table holds the exact integral
// for one voxel length, scaled to others by the power law (exact for the opacity, whose
// optical depth is linear in the length; for the colour exact when the value is constant).
// Otherwise the transfer function at the mean value stands for the segment. Straight-line
// code: every case is a select.
void addSegment(vec2 front, vec2 back, float voxels, inout vec4 acc) {
    // Validity runs linearly too: only the part where it is at least ½ counts.
    bool validFront = front.y >= 0.5, validBack = back.y >= 0.5;
    float gd = back.y - front.y;
    float u = validFront == validBack ? 1.0 : clamp((0.5 - front.y) / gd, 0.0, 1.0);
    float xf = validFront ? front.x : mix(front.x, back.x, u);
    float xb = validBack ? back.x : mix(front.x, back.x, u);
    voxels *= validFront == validBack ? (validFront ? 1.0 : 0.0) : (validFront ? u : 1.0 - u);
    float dx = xb - xf;
    bool level = abs(dx) < 1e-12;
    float inv = 1.0 / (level ? 1.0 : dx);
    float u0 = -xf * inv, u1 = (1.0 - xf) * inv;
    bool inRange = xf >= 0.0 && xf <= 1.0;
    float lo = level ? (inRange ? 0.0 : 1.0) : max(min(u0, u1), 0.0);
    float hi = level ? 1.0 : min(max(u0, u1), 1.0);
    voxels *= max(hi - lo, 0.0);
    float cf = clamp(xf + lo * dx, 0.0, 1.0), cb = clamp(xf + hi * dx, 0.0, 1.0);
#ifdef PREINTEGRATED
    vec4 s = textureLod(uPreint, vec2(cf, cb), 0.0);
#else
    vec4 tf = textureLod(uTransfer, 0.5 * (cf + cb), 0.0);
    vec4 s = vec4(tf.rgb * tf.a, tf.a);
#endif
    float alpha = 1.0 - pow(max(1.0 - s.a, 1e-30), voxels);
    s.rgb *= s.a > 1e-6 ? alpha / s.a : voxels;
    acc += (1.0 - acc.a) * vec4(s.rgb, alpha);
}
