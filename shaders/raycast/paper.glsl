// The paper's method (volume_raycast.frag with PAPER): N equidistant samples per ray.

// Adds the sample at `uvs` standing for a segment `dt` long to `acc`.
void integrate(vec3 uvs, float dt, float voxelLength, inout vec4 acc) {
    // Opacity is per voxel length: corrected for the segment this sample stands for.
    compositeValue(uTransfer, storedValue(gridIndex(uvs)), uTfMin, uTfMax, dt / voxelLength, acc);
}

// The paper: N equidistant samples between entry and exit, nothing skipped. A part of the ray
// gets its share of them.
int march(vec3 d, float tEnter, float tExit, float share, inout vec4 acc) {
    int samples = 0;
    int n = max(int(ceil(float(uSamples) * share)), 1);
    float dt = (tExit - tEnter) / float(n);
    for (int i = 0; i < n; ++i) {
        float t = tEnter + (float(i) + 0.5) * dt;
        VolumePoint pt = locate(t * d);
        if (!insideVolume(pt.uvs)) continue;
        integrate(pt.uvs, dt, voxelLengthAlong(pt, d), acc);
        ++samples;
    }
    return samples;
}
