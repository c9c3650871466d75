/* placeholder: video is being written */
typedef int taxis_placeholder_video;
