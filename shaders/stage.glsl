// The stage: the tiled square ring, its trim and sides, the floor around it. Colours come
// from the geometry; light and distance fog are worked out per vertex.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform float u_fog_start;
uniform float u_fog_end;
uniform vec3 u_fog_color;

in vec3 in_position;
in vec3 in_normal;
in vec3 in_color;

out vec3 v_color;

void main() {
    float light = 0.6 + 0.4 * max(dot(in_normal, u_light_dir), 0.0);
    float fog = clamp((distance(u_eye, in_position) - u_fog_start) / (u_fog_end - u_fog_start),
                      0.0, 1.0);
    v_color = mix(in_color * light, u_fog_color, fog);
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}

#elif defined FRAGMENT_SHADER

in vec3 v_color;
out vec4 f_color;

void main() {
    f_color = vec4(v_color, 1.0);
}

#endif
