// Front-to-back compositing both ray casters share (volume_raycast.frag, volume_cartesian.frag):
// premultiplied alpha, an opacity per voxel length corrected for the length a sample stands for
// (α′ = 1 − (1 − α)^(Δ/Δvoxel), so a change of step or of exaggeration does not change the look
// of a column), and early termination once a ray is all but opaque.
const float OPAQUE = 0.996;  // remaining light below 0.4 %: under one 8-bit step
const int MAX_STEPS = 8192;

// A value as a coordinate across the transfer function's range [lo, hi] (0…1 inside it).
float transferCoordinate(float value, float lo, float hi) {
    return (value - lo) / (hi - lo);
}

// Adds the transfer-function sample `tf` (linear RGB, opacity per voxel length) standing for a
// segment `voxels` voxel lengths long to the premultiplied `acc`.
void compositeSample(vec4 tf, float voxels, inout vec4 acc) {
    float alpha = 1.0 - pow(max(1.0 - tf.a, 0.0), voxels);
    acc.rgb += (1.0 - acc.a) * alpha * tf.rgb;
    acc.a += (1.0 - acc.a) * alpha;
}

// Adds one sample of a sampling ray caster (the paper's march, the Cartesian baseline): `sv`
// is (value in data units, validity), standing for a segment `voxels` voxel lengths long. A
// missing sample (validity below ½) or one outside the transfer function's range [lo, hi]
// adds nothing.
void compositeValue(sampler1D transfer, vec2 sv, float lo, float hi, float voxels, inout vec4 acc) {
    if (sv.y < 0.5) return;
    float x = transferCoordinate(sv.x, lo, hi);
    if (x < 0.0 || x > 1.0) return;
    compositeSample(textureLod(transfer, x, 0.0), voxels, acc);
}
