/* placeholder: scene is being written */
typedef int taxis_placeholder_scene;
