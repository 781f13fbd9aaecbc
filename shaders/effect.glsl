// Impact effects: camera-facing sprites drawn procedurally, five-pointed stars on a hit
// (the kids' fighters of the era) and soft dust puffs on a fall. Alpha-blended.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
uniform vec3 u_right;
uniform vec3 u_up;

in vec2 in_corner;             // -1..1 quad corner
in vec3 in_center;
in float in_size;
in float in_spin;
in vec4 in_color;
in float in_kind;              // 0 = star, 1 = dust, 2 = spark

out vec2 v_uv;
out vec4 v_color;
flat out int v_kind;

void main() {
    float c = cos(in_spin), s = sin(in_spin);
    vec2 corner = vec2(c * in_corner.x - s * in_corner.y, s * in_corner.x + c * in_corner.y);
    vec3 world = in_center + (u_right * corner.x + u_up * corner.y) * in_size;
    v_uv = in_corner;
    v_color = in_color;
    v_kind = int(in_kind + 0.5);
    gl_Position = u_view_proj * vec4(world, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec2 v_uv;
in vec4 v_color;
flat in int v_kind;

out vec4 f_color;

float star(vec2 p) {
    // Distance-like value of a five-pointed star: 0 inside, rising outside.
    float a = atan(p.x, p.y);
    float r = length(p);
    float k = 6.2831853 / 5.0;
    float m = abs(mod(a + k * 0.5, k) - k * 0.5) / (k * 0.5);
    float edge = mix(1.0, 0.45, m);
    return r - edge * 0.95;
}

void main() {
    float alpha;
    vec3 c = v_color.rgb;
    if (v_kind == 0) {
        float d = star(v_uv);
        alpha = 1.0 - smoothstep(-0.04, 0.04, d);
        float outline = smoothstep(-0.2, -0.1, d);
        c = mix(c, vec3(0.45, 0.2, 0.0), outline * 0.8);
    } else if (v_kind == 1) {
        float r = length(v_uv);
        alpha = (1.0 - smoothstep(0.3, 1.0, r)) * 0.8;
    } else {
        float r = length(v_uv);
        alpha = 1.0 - smoothstep(0.0, 1.0, r);
        c += vec3(0.4) * (1.0 - r);
    }
    if (alpha <= 0.01) discard;
    f_color = vec4(c, alpha * v_color.a);
}

#endif
