/* placeholder: render is being written */
typedef int taxis_placeholder_render;
