/* placeholder: glctx is being written */
typedef int taxis_placeholder_glctx;
