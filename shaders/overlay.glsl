// The text layer (the patent's "scroll screen", composited over the 3D frame by priority):
// glyphs from an atlas rasterised with Pillow, and solid boxes for the health bars, in
// pixels from the top-left corner.

#if defined VERTEX_SHADER

uniform vec2 u_screen;

in vec2 in_position;
in vec2 in_uv;
in vec4 in_color;

out vec2 v_uv;
out vec4 v_color;

void main() {
    v_uv = in_uv;
    v_color = in_color;
    vec2 ndc = vec2(in_position.x / u_screen.x * 2.0 - 1.0, 1.0 - in_position.y / u_screen.y * 2.0);
    gl_Position = vec4(ndc, 0.0, 1.0);
}

#elif defined FRAGMENT_SHADER

uniform sampler2D u_atlas;

in vec2 v_uv;
in vec4 v_color;

out vec4 f_color;

void main() {
    float coverage = texture(u_atlas, v_uv).r;
    if (coverage * v_color.a <= 0.003) discard;
    f_color = vec4(v_color.rgb, v_color.a * coverage);
}

#endif
