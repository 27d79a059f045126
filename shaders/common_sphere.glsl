// The Earth sphere, camera-relative (uEarthCenter, uEarthRadius, uEarthC from the camera block).
// uEarthC = |o|² − R² is formed in double on the CPU: in float it would cancel to noise when the
// camera is near the surface.
#include "common_camera.glsl"

// Distance along the unit ray d from the camera to the sphere's first hit, or −1 on a miss.
// The root is taken as c / (b + √disc), the form that does not cancel when c is small.
float intersectEarth(vec3 d) {
    float b = dot(d, uEarthCenter);
    float disc = b * b - uEarthC;
    if (disc < 0.0) return -1.0;
    float s = sqrt(disc);
    if (uEarthC > 0.0) {
        // Camera outside: the near root, if the sphere is ahead.
        return b > 0.0 ? uEarthC / (b + s) : -1.0;
    }
    return b + s;  // camera inside the sphere: the far root
}
