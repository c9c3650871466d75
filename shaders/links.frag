#version 330 core
// links: the per-link colour, edge coverage from the distance to the centre
// line (u_width wide plus a one-pixel ramp: the line is rasterised wider).
flat in vec4 v_seg;
flat in vec4 v_color;
out vec4 frag;
uniform vec2 u_origin;                  // viewport origin in window pixels
uniform float u_width;
void main()
{
    vec2 p = gl_FragCoord.xy - u_origin - v_seg.xy;
    vec2 d = v_seg.zw - v_seg.xy;
    float len = max(length(d), 1e-6);
    float across = abs(p.x * d.y - p.y * d.x) / len;
    float alpha = clamp(0.5 * u_width + 0.5 - across, 0.0, 1.0);
    if (alpha <= 0.0) discard;
    frag = vec4(v_color.rgb, alpha);
}
