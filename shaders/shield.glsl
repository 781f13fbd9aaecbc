// The mesh shield (patent embodiment 2): a curved disc whose pixels are dropped in a
// regular screen-door pattern (4x4 ordered dither, no alpha blending), so the defender
// shows through the holes. It is drawn with priority over its owner: its depth is pulled
// towards the eye along the view ray, which keeps its place on screen but wins against
// the owner's limbs that poke through it.

#if defined VERTEX_SHADER

uniform mat4 u_view;
uniform mat4 u_proj;
uniform mat4 u_model;
uniform float u_priority_m;    // how far towards the eye the depth is pulled

in vec3 in_position;
in vec3 in_normal;

out vec3 v_normal;
out float v_edge;

void main() {
    vec4 view = u_view * u_model * vec4(in_position, 1.0);
    float dist = length(view.xyz);
    view.xyz *= max(dist - u_priority_m, 0.05) / dist;   // same ray, nearer depth
    v_normal = mat3(u_view * u_model) * in_normal;
    v_edge = in_normal.x * 0.0 + length(in_position.xy);
    gl_Position = u_proj * view;
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_color;
uniform float u_radius;
uniform float u_coverage;      // share of pixels kept, in [0, 1]
uniform float u_flash;         // 1 on a blocked blow, fading

in vec3 v_normal;
in float v_edge;

out vec4 f_color;

// The 4x4 Bayer matrix [0 8 2 10; 12 4 14 6; 3 11 1 9; 15 7 13 5] from the pixel's bits.
float bayer4(ivec2 p) {
    int a = p.x ^ p.y;
    int v = ((a & 1) << 3) | ((p.y & 1) << 2) | (a & 2) | ((p.y & 2) >> 1);
    return (float(v) + 0.5) / 16.0;
}

void main() {
    float threshold = bayer4(ivec2(gl_FragCoord.xy) & 3);
    float rim = smoothstep(u_radius * 0.82, u_radius, v_edge);
    if (threshold > max(u_coverage, rim)) discard;
    vec3 n = normalize(v_normal);
    float glow = 0.55 + 0.45 * abs(n.z);
    vec3 c = mix(u_color * glow, vec3(1.0), max(rim * 0.6, u_flash));
    f_color = vec4(c, 1.0);
}

#endif
