/* reference: folders of reference frames, for `taxis run --reference DIR`
 * and `taxis diff DIR DIR`. A folder of frames holds NNNNNN.png (the step,
 * 6 digits); a run folder stands for its frames/. */
#ifndef TAXIS_CLI_REFERENCE_H
#define TAXIS_CLI_REFERENCE_H

#include <stddef.h>
#include <stdio.h>

#include "media/image.h"

/* The steps of the frames NNNNNN.png in dir, ascending (diff images and
 * other files left out). *steps malloc'ed (NULL when none). Returns the
 * count, or -1 when dir cannot be read (err says why). */
long taxis_frames_list(const char *dir, long **steps, char *err, size_t errlen);

/* The folder of frames that `path` names: path/frames when path is a run
 * folder (it has frames/), else path. 0, or -1 (err: path is no folder, or
 * holds no frame; with allow_empty a folder without frames, or a path not
 * there yet, is accepted). */
int taxis_frames_resolve(const char *path, char *dir, size_t dirlen, int allow_empty, char *err,
                         size_t errlen);

/* taxis diff A B of two folders: every frame of either side, compared by
 * name; a frame on one side only is missing. One line a frame that fails
 * or is missing, then a summary, on f. outdir (NULL: none) receives
 * NNNNNN.diff.png of each failing frame. Returns 0 all pass, 1 not (or no
 * memory to compare a frame: no verdict, the message on stderr), 2 a
 * folder or a frame cannot be read. */
int taxis_frames_diff(const char *a, const char *b, const struct taxis_diff_tolerance *tol,
                      const char *outdir, FILE *f);

/* --update-reference: copy each frame of `frames` (a run's frames/) into
 * refdir (created if need be; each copy written whole, then renamed), and
 * remove refdir's frames that `frames` does not have. *copied, *removed:
 * the counts. 0, or -1 with err. */
int taxis_frames_update(const char *frames, const char *refdir, long *copied, long *removed, char *err,
                        size_t errlen);

#endif
