// The background: a gradient sky from just below the horizon up, drawn last behind
// everything (at the far plane, depth-tested), so only the pixels the stage leaves
// uncovered pay for it, and none below the horizon are even tested.

#if defined VERTEX_SHADER

uniform vec3 u_top;
uniform vec3 u_horizon;
uniform float u_horizon_y;     // screen height of the horizon, -1..1

in vec2 in_position;
out vec3 v_color;

void main() {
    // The strip spans -1..1; squeeze it into [horizon - a margin, top of the screen].
    float bottom = max(-1.0, u_horizon_y - 0.15);
    float y = mix(bottom, 1.0, in_position.y * 0.5 + 0.5);
    float t = clamp((y - u_horizon_y) / (1.0 - u_horizon_y), 0.0, 1.0);
    v_color = mix(u_horizon, u_top, sqrt(t));
    gl_Position = vec4(in_position.x, y, 0.99999, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec3 v_color;
out vec4 f_color;

void main() {
    f_color = vec4(v_color, 1.0);
}

#endif
