#version 330 core
// heatlayer: the heatmap cells (as heatmap.frag) with the CPU layer of
// links and particles (as layer.frag: premultiplied RGBA8, row 0 at the top
// of the domain) blended over them in the same fragment, so the domain is
// filled once: layer + (1 - layer alpha) heat. Rows outside
// [u_origin.z, u_origin.w] hold nothing this frame.
out vec4 frag;
uniform sampler2D u_field;      // RGBA8 cells, row 0 at y = -a
uniform sampler2D u_layer;      // the CPU layer, one texel a domain pixel
uniform vec3 u_grid;            // viewport origin x, y (window pixels), pixels per cell
uniform vec4 u_origin;          // viewport origin x, y (window pixels), first and last row
void main()
{
    int P = textureSize(u_field, 0).x;
    ivec2 cell = clamp(ivec2(floor((gl_FragCoord.xy - u_grid.xy) / u_grid.z)), ivec2(0), ivec2(P - 1));
    vec3 heat = texelFetch(u_field, cell, 0).rgb;
    int S = textureSize(u_layer, 0).x;
    ivec2 p = ivec2(gl_FragCoord.xy - u_origin.xy);
    int row = S - 1 - p.y;
    vec4 over = row < int(u_origin.z) || row > int(u_origin.w) ? vec4(0.0)
                                                                : texelFetch(u_layer, ivec2(p.x, row), 0);
    frag = vec4(over.rgb + (1.0 - over.a) * heat, 1.0);
}
