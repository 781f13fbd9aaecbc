// Fighters: each vertex rides one joint of the skeleton; the head joint also carries the
// patent's per-axis shock scale S' (step 203: folded into the part's model transform, in
// the head's own axes, about its centre). Gouraud-lit per vertex, as mid-90s 3D fighters
// were: a warm key light in gentle bands, a cool fill from the sky, and a rim light that
// keeps the silhouette readable against the floor.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
uniform mat4 u_model;          // the fighter's place and facing in the world
uniform mat4 u_joints[16];     // rigid joint transforms, fighter-local
uniform vec3 u_joint_scale[16];
uniform vec3 u_eye;
uniform vec3 u_light_dir;      // towards the light
uniform vec3 u_tint;           // flash on hit, white = none
uniform float u_fog_start;
uniform float u_fog_end;

in vec3 in_position;
in vec3 in_normal;
in vec3 in_color;
in float in_joint;

out vec3 v_color;
out float v_fog;

void main() {
    int j = int(in_joint + 0.5);
    vec3 scale = u_joint_scale[j];
    mat4 m = u_model * u_joints[j];
    vec4 world = m * vec4(in_position * scale, 1.0);
    vec3 n = normalize(mat3(m) * (in_normal / scale));
    vec3 to_eye = normalize(u_eye - world.xyz);
    float key = max(dot(n, u_light_dir), 0.0);
    key = floor(key * 3.0 + 0.6) / 3.0 * 0.6 + key * 0.4;
    float sky = 0.5 + 0.5 * n.y;
    float facing = max(dot(n, to_eye), 0.0);
    float rim = (1.0 - facing) * (1.0 - facing) * (1.0 - facing);
    vec3 lit = in_color * (vec3(1.0, 0.96, 0.9) * key * 0.8 + vec3(0.55, 0.62, 0.8) * sky * 0.45)
             + vec3(0.9, 0.95, 1.0) * rim * 0.35;
    v_color = lit * u_tint;
    v_fog = clamp((distance(u_eye, world.xyz) - u_fog_start) / (u_fog_end - u_fog_start), 0.0, 1.0);
    gl_Position = u_view_proj * world;
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_fog_color;

in vec3 v_color;
in float v_fog;

out vec4 f_color;

void main() {
    f_color = vec4(mix(v_color, u_fog_color, v_fog * 0.6), 1.0);
}

#endif
