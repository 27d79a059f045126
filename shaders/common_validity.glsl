// Validity stored over a box (volume::PreparedVolume::validityBox): outside it every voxel is
// valid. Both ray casters read it this way (common_volume.glsl for the spherical texture,
// volume_cartesian.frag for the Cartesian box); the window's bounds come from the CPU
// (validityWindow in engine/volume/src/ray_caster.cpp), so the test is six comparisons.

// Whether grid index `index` must be read from the box: on the box's side of each face that is
// not the grid's edge. lo.w = 1 where there is a box at all.
bool inValidityWindow(vec3 index, vec4 lo, vec4 hi) {
    return lo.w != 0.0 && all(greaterThanEqual(index, lo.xyz)) && all(lessThanEqual(index, hi.xyz));
}

// The box texture's coordinate of grid index `index` (origin: the box's first grid point,
// scale: 1 / its points per axis).
vec3 validityCoordinate(vec3 index, vec4 origin, vec4 scale) {
    return (index - origin.xyz + 0.5) * scale.xyz;
}
