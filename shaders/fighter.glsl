// Fighters: each vertex rides one joint of the skeleton; the head joint also carries the
// patent's per-axis shock scale S' (step 203: folded into the part's model transform, in
// the head's own axes, about its centre). Lit like a mid-90s 3D fighter: a warm key light,
// a cool fill from the sky, a rim light that keeps the silhouette readable, soft banding.

#if defined VERTEX_SHADER

uniform mat4 u_view_proj;
uniform mat4 u_model;          // the fighter's place and facing in the world
uniform mat4 u_joints[16];     // rigid joint transforms, fighter-local
uniform vec3 u_joint_scale[16];

in vec3 in_position;
in vec3 in_normal;
in vec3 in_color;
in float in_joint;

out vec3 v_normal;
out vec3 v_color;
out vec3 v_world;

void main() {
    int j = int(in_joint + 0.5);
    vec3 scale = u_joint_scale[j];
    mat4 m = u_model * u_joints[j];
    vec4 world = m * vec4(in_position * scale, 1.0);
    v_world = world.xyz;
    v_normal = normalize(mat3(m) * (in_normal / scale));
    v_color = in_color;
    gl_Position = u_view_proj * world;
}

#elif defined FRAGMENT_SHADER

uniform vec3 u_eye;
uniform vec3 u_light_dir;      // towards the light
uniform vec3 u_tint;           // flash on hit, white = none
uniform float u_fog_start;
uniform float u_fog_end;
uniform vec3 u_fog_color;

in vec3 v_normal;
in vec3 v_color;
in vec3 v_world;

out vec4 f_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 to_eye = normalize(u_eye - v_world);
    if (dot(n, to_eye) < 0.0) n = -n;
    float key = max(dot(n, u_light_dir), 0.0);
    key = floor(key * 3.0 + 0.6) / 3.0 * 0.6 + key * 0.4;     // gentle bands
    float sky = 0.5 + 0.5 * n.y;
    float rim = pow(1.0 - max(dot(n, to_eye), 0.0), 3.0);
    vec3 h = normalize(u_light_dir + to_eye);
    float spec = pow(max(dot(n, h), 0.0), 40.0) * 0.25;
    vec3 lit = v_color * (vec3(1.0, 0.96, 0.9) * key * 0.8 + vec3(0.55, 0.62, 0.8) * sky * 0.45)
             + vec3(0.9, 0.95, 1.0) * rim * 0.35 + vec3(spec);
    lit *= u_tint;
    float fog = clamp((distance(u_eye, v_world) - u_fog_start) / (u_fog_end - u_fog_start), 0.0, 1.0);
    f_color = vec4(mix(lit, u_fog_color, fog * 0.6), 1.0);
}

#endif
