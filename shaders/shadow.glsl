// Blob shadows under the fighters: soft dark discs lying on the ring, fading as a fighter
// rises, as the era's fighting games drew them.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
in vec3 in_position;
in vec2 in_uv;
in float in_strength;
out vec2 v_uv;
out float v_strength;

void main() {
    v_uv = in_uv;
    v_strength = in_strength;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec2 v_uv;
in float v_strength;
out vec4 f_color;

void main() {
    float a = v_strength * (1.0 - smoothstep(0.45, 1.0, length(v_uv)));
    if (a <= 0.004) discard;
    f_color = vec4(0.05, 0.04, 0.08, a);
}

#endif
