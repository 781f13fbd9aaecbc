// The background: a full-screen gradient sky with a low sun haze behind the ring.

#if defined VERTEX_SHADER

in vec2 in_position;
out vec2 v_uv;

void main() {
    v_uv = in_position * 0.5 + 0.5;
    gl_Position = vec4(in_position, 0.9999, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_top;
uniform vec3 u_horizon;
uniform float u_horizon_y;     // screen height of the horizon, 0..1

in vec2 v_uv;
out vec4 f_color;

void main() {
    float t = clamp((v_uv.y - u_horizon_y) / (1.0 - u_horizon_y), 0.0, 1.0);
    vec3 c = mix(u_horizon, u_top, pow(t, 0.7));
    float haze = exp(-pow((v_uv.x - 0.5) * 2.2, 2.0)) * exp(-t * 6.0);
    c += vec3(1.0, 0.85, 0.6) * haze * 0.35;
    if (v_uv.y < u_horizon_y) c = u_horizon * 0.8;
    f_color = vec4(c, 1.0);
}

#endif
