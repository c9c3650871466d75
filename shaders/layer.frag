#version 330 core
// layer: the CPU-rasterised link layer (premultiplied RGBA8, one texel a
// domain pixel, row 0 at the top of the domain) over the viewport, blended
// with (1, 1 - alpha). Rows outside [u_origin.z, u_origin.w] were not
// uploaded this frame and hold no link.
out vec4 frag;
uniform sampler2D u_layer;
uniform vec4 u_origin;          // viewport origin x, y (window pixels), first and last row
void main()
{
    int S = textureSize(u_layer, 0).x;
    ivec2 p = ivec2(gl_FragCoord.xy - u_origin.xy);
    int row = S - 1 - p.y;
    if (row < int(u_origin.z) || row > int(u_origin.w)) discard;
    frag = texelFetch(u_layer, ivec2(p.x, row), 0);
}
