// The stage: the square ring (tiled top, trimmed edge, sides), the floor around it, and
// the blob shadows of the fighters. Tiles and fog give the floor depth.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;

in vec3 in_position;
in vec3 in_normal;
in vec3 in_color;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;

void main() {
    v_world = in_position;
    v_normal = in_normal;
    v_color = in_color;
    gl_Position = u_view_proj * vec4(in_position, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform float u_ring_half;
uniform vec4 u_shadows[2];     // xz centre, radius, strength for each fighter
uniform float u_fog_start;
uniform float u_fog_end;
uniform vec3 u_fog_color;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;

out vec4 f_color;

void main() {
    vec3 c = v_color;
    if (v_normal.y > 0.5) {
        // Tiles: a soft checker with grout lines, a bright border at the ring's edge.
        vec2 tile = v_world.xz / 0.65;
        vec2 f = abs(fract(tile) - 0.5);
        float grout = smoothstep(0.47, 0.5, max(f.x, f.y));
        float checker = mod(floor(tile.x) + floor(tile.y), 2.0);
        c *= 0.92 + 0.08 * checker;
        c = mix(c, c * 0.7, grout);
        float edge = u_ring_half - max(abs(v_world.x), abs(v_world.z));
        if (v_world.y > -0.01) {
            c = mix(c, vec3(0.95, 0.85, 0.35), 1.0 - smoothstep(0.0, 0.1, abs(edge - 0.06)));
        }
        for (int i = 0; i < 2; ++i) {
            float d = distance(v_world.xz, u_shadows[i].xy) / u_shadows[i].z;
            c *= 1.0 - u_shadows[i].w * (1.0 - smoothstep(0.45, 1.0, d));
        }
    }
    float light = 0.55 + 0.45 * max(dot(normalize(v_normal), u_light_dir), 0.0);
    c *= light;
    float fog = clamp((distance(u_eye, v_world) - u_fog_start) / (u_fog_end - u_fog_start), 0.0, 1.0);
    f_color = vec4(mix(c, u_fog_color, fog), 1.0);
}

#endif
