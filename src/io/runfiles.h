/* runfiles: every file and folder a run writes in its folder, in one
 * table (docs/OUTPUT.md). The writers name their files from it, --force
 * removes (and a refused --out recognises) exactly its rows, a resume
 * keeps, goes on with or removes each as its row says; a file the table
 * does not list is the user's and stays. A new output file is one more
 * row (tests/runfiles_test.sh fails on a file a run writes that no row
 * names). */
#ifndef TAXIS_IO_RUNFILES_H
#define TAXIS_IO_RUNFILES_H

#include <stddef.h>

/* The rows, in the order of taxis_runfiles; the top files first, in the
 * order a refused --out looks for them. */
enum taxis_runfile_id {
    TAXIS_RUNFILE_SCENE,
    TAXIS_RUNFILE_SERIES,
    TAXIS_RUNFILE_STRUCTURES_CSV,
    TAXIS_RUNFILE_EVENTS,
    TAXIS_RUNFILE_JOINS,
    TAXIS_RUNFILE_MOVIE,
    TAXIS_RUNFILE_MOVIE_RESUME,
    TAXIS_RUNFILE_CHECKPOINT,
    TAXIS_RUNFILE_FIGURE,
    TAXIS_RUNFILE_STRUCTURES_PNG,
    TAXIS_RUNFILE_ACTIVE_PNG,
    TAXIS_RUNFILE_PARTICLES_PVD,
    TAXIS_RUNFILE_SIGNAL_PVD,
    TAXIS_RUNFILE_STRUCTURES_PVD,
    TAXIS_RUNFILE_LOCK,
    /* the folders, in the order a refused --out looks for them */
    TAXIS_RUNFILE_FRAMES,
    TAXIS_RUNFILE_PARTICLES,
    TAXIS_RUNFILE_LINKS,
    TAXIS_RUNFILE_SIGNAL,
    TAXIS_RUNFILE_STRUCTURES,
    TAXIS_RUNFILE_PANELS,
    /* the files in them */
    TAXIS_RUNFILE_FRAME,
    TAXIS_RUNFILE_FRAME_DIFF,
    TAXIS_RUNFILE_DUMP_JSON,
    TAXIS_RUNFILE_DUMP_CSV,
    TAXIS_RUNFILE_DUMP_VTU,
    TAXIS_RUNFILE_LINKS_CSV,
    TAXIS_RUNFILE_SIGNAL_VTI,
    TAXIS_RUNFILE_STRUCTURES_VTP,
    TAXIS_RUNFILE_PANEL,
    TAXIS_RUNFILE_PANELS_TXT,
    TAXIS_RUNFILE_COUNT,
    TAXIS_RUNFILE_TOP = -1 /* a row's `in`: the run folder itself */
};

enum taxis_runfile_kind {
    TAXIS_RUNFILE_FILE,   /* one file of that name */
    TAXIS_RUNFILE_FOLDER, /* a folder, removed by --force once it holds nothing else */
    TAXIS_RUNFILE_STEPS,  /* NNNNNN.EXT, a file a step: the step of 6 digits or more, EXT the name */
};

/* What a resume (--resume) does with it. */
enum taxis_runfile_resume {
    TAXIS_RESUME_KEEPS,     /* keeps it as it is (the steps before the checkpoint) */
    TAXIS_RESUME_CONTINUES, /* cuts it to the checkpoint's length and appends, from NAME.part if
                             * a run was writing it (its temporary name is kept) */
    TAXIS_RESUME_CUTS,      /* cuts it to what the checkpoint counts (the movie's whole seconds) */
    TAXIS_RESUME_REWRITES,  /* writes it anew */
    TAXIS_RESUME_REMOVES,   /* removes it: a stopped resume's leftover */
};

struct taxis_runfile {
    const char *name; /* "series.csv", "frames"; a STEPS row: EXT ("png") */
    enum taxis_runfile_kind kind;
    enum taxis_runfile_id in; /* the folder row it lies in, or TAXIS_RUNFILE_TOP */
    const char *written_by;   /* the source that writes it */
    enum taxis_runfile_resume resume;
    int forced; /* 1: the run's, cleared by --force; 0: kept (the lock) */
};

extern const struct taxis_runfile taxis_runfiles[TAXIS_RUNFILE_COUNT];

/* The temporary names a file of the run has while written, NULL-ended:
 * ".part" (data files, checkpoint) and ".tmp" (PNG files). */
extern const char *const taxis_runfile_temp[];

/* Row id's path below the run folder: "series.csv", "frames",
 * "particles/000300.csv" (step: of a STEPS row, else unused). 0, or -1:
 * longer than len (never cut short). */
int taxis_runfile_name(char *buf, size_t len, enum taxis_runfile_id id, long step);
/* DIR/ and taxis_runfile_name. 0 or -1 (too long). */
int taxis_runfile_path(char *buf, size_t len, const char *dir, enum taxis_runfile_id id, long step);
/* NNNNNN.EXT of a STEPS row, its name in its folder. 0 or -1 (too long). */
int taxis_runfile_step_name(char *buf, size_t len, enum taxis_runfile_id id, long step);
/* FOLDER/NNNNNN.EXT of a STEPS row in any folder (the frames of a
 * reference). 0 or -1 (too long). */
int taxis_runfile_step_in(char *buf, size_t len, const char *folder, enum taxis_runfile_id id, long step);

/* The row that name, an entry of the folder of row `in` (TAXIS_RUNFILE_TOP:
 * the run folder), is; *temp set to 1 if it is that row's file under a
 * temporary name. -1: no row (a file of the user's). */
int taxis_runfile_match(enum taxis_runfile_id in, const char *name, int *temp);

#endif
