// Flat colour, no lighting: the debug lines (the simulation's hit and hurt volumes and
// shield disc over the models) and the render benchmark's bare baseline program.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
in vec3 in_position;
in vec3 in_color;
out vec3 v_color;

void main() {
    v_color = in_color;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec3 v_color;
out vec4 f_color;

void main() {
    f_color = vec4(v_color, 1.0);
}

#endif
