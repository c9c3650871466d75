/* vtk: VTK XML files of a dump (vtk.h). The format is VTK's "XML File
 * Formats" (vtk.org's file-formats document): an XML header whose
 * DataArrays point by offset into one block of raw binary data appended
 * after it, each array there preceded by its length in bytes. */
#include "model/util.h"
#include "vtk.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/detect_internal.h"
#include "file.h"
#include "runfiles.h"
#include "scene/scene_internal.h"
#include "model/sim_internal.h"
#include "taxis/sim.h"

/* One DataArray: its values, appended raw. */
struct array {
    const char *name; /* NULL: no Name attribute (Points, cell arrays) */
    const char *type; /* Float64, Int64, Int32, UInt8 */
    int components;
    const void *data;
    size_t bytes;
};

static const char *byte_order(void)
{
    const uint16_t one = 1;
    unsigned char first;
    memcpy(&first, &one, 1);
    return first ? "LittleEndian" : "BigEndian";
}

static void file_header(FILE *f, const char *type)
{
    fprintf(f,
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"%s\" version=\"1.0\" byte_order=\"%s\" "
            "header_type=\"UInt64\">\n",
            type, byte_order());
}

/* The DataArray tags of a[0..n), their offsets counted from *offset on. */
static void array_tags(FILE *f, const struct array *a, int n, uint64_t *offset)
{
    for (int k = 0; k < n; k++) {
        fprintf(f, "      <DataArray type=\"%s\"", a[k].type);
        if (a[k].name) fprintf(f, " Name=\"%s\"", a[k].name);
        if (a[k].components > 1) fprintf(f, " NumberOfComponents=\"%d\"", a[k].components);
        fprintf(f, " format=\"appended\" offset=\"%llu\"/>\n", (unsigned long long)*offset);
        *offset += sizeof(uint64_t) + a[k].bytes;
    }
}

/* The appended block: "_", then each array's length and bytes. */
static void appended(FILE *f, const struct array *a, int n)
{
    fputs("  <AppendedData encoding=\"raw\">\n   _", f);
    for (int k = 0; k < n; k++) {
        uint64_t len = a[k].bytes;
        fwrite(&len, sizeof len, 1, f);
        if (a[k].bytes) fwrite(a[k].data, 1, a[k].bytes, f);
    }
    fputs("\n  </AppendedData>\n</VTKFile>\n", f);
}

/* Scratch of the particle file, freed together. */
struct particle_arrays {
    double *points, *weight;
    int64_t *ids, *conn, *offsets;
    int32_t *state, *structure, *type;
    uint8_t *types, *is_link;
    int *li, *lj;
};

static void particle_arrays_free(struct particle_arrays *p)
{
    free(p->points);
    free(p->weight);
    free(p->ids);
    free(p->conn);
    free(p->offsets);
    free(p->state);
    free(p->structure);
    free(p->type);
    free(p->types);
    free(p->is_link);
    free(p->li);
    free(p->lj);
}

/* Fill the cells: n vertices, then the nl links. -1 out of memory. */
static int particle_cells(struct particle_arrays *p, const struct taxis_sim *sim, size_t nl)
{
    const size_t n = taxis_sim_agent_count(sim), nc = n + nl;
    p->conn = malloc((n + 2 * nl + 1) * sizeof *p->conn);
    p->offsets = malloc((nc + 1) * sizeof *p->offsets);
    p->types = malloc(nc + 1);
    p->is_link = malloc(nc + 1);
    p->weight = malloc((nc + 1) * sizeof *p->weight);
    p->li = malloc((nl + 1) * sizeof *p->li);
    p->lj = malloc((nl + 1) * sizeof *p->lj);
    if (!p->conn || !p->offsets || !p->types || !p->is_link || !p->weight || !p->li || !p->lj) return -1;
    for (size_t i = 0; i < n; i++) {
        p->conn[i] = (int64_t)i;
        p->offsets[i] = (int64_t)i + 1;
        p->types[i] = 1; /* VTK_VERTEX */
        p->is_link[i] = 0;
        p->weight[i] = 0.0;
    }
    if (nl) taxis_detect_links(taxis_sim_detect(sim), p->li, p->lj, p->weight + n);
    for (size_t k = 0; k < nl; k++) {
        p->conn[n + 2 * k] = p->li[k];
        p->conn[n + 2 * k + 1] = p->lj[k];
        p->offsets[n + k] = (int64_t)(n + 2 * k + 2);
        p->types[n + k] = 3; /* VTK_LINE */
        p->is_link[n + k] = 1;
    }
    return 0;
}

static int write_particles(const char *path, const struct taxis_sim *sim, char *err, size_t errlen)
{
    const size_t n = taxis_sim_agent_count(sim);
    const size_t nl = taxis_sim_detect(sim) ? taxis_detect_link_count(taxis_sim_detect(sim)) : 0, nc = n + nl;
    const double *x, *y, *vx, *vy, *ax, *ay;
    taxis_sim_positions(sim, &x, &y);
    taxis_sim_chemotactic_velocity(sim, &vx, &vy);
    taxis_sim_diffusion_velocity(sim, &ax, &ay);
    struct particle_arrays p;
    memset(&p, 0, sizeof p);
    p.points = malloc((3 * n + 1) * sizeof *p.points);
    p.ids = malloc((n + 1) * sizeof *p.ids);
    p.state = malloc((n + 1) * sizeof *p.state);
    p.structure = malloc((n + 1) * sizeof *p.structure);
    p.type = malloc((n + 1) * sizeof *p.type);
    if (!p.points || !p.ids || !p.state || !p.structure || !p.type || particle_cells(&p, sim, nl) != 0) {
        particle_arrays_free(&p);
        snprintf(err, errlen, "%s: out of memory", path);
        return -1;
    }
    const int *st = taxis_sim_detect(sim) ? taxis_detect_states(taxis_sim_detect(sim)) : NULL;
    const int *sid = taxis_sim_detect(sim) ? taxis_detect_structure_of(taxis_sim_detect(sim)) : NULL;
    /* the type with differentiation only, as the CSV dump's column: files
     * without it stay as they were */
    const int *type = taxis_sim_types(sim);
    for (size_t i = 0; i < n; i++) {
        p.points[3 * i] = x[i];
        p.points[3 * i + 1] = y[i];
        p.points[3 * i + 2] = 0.0;
        p.ids[i] = (int64_t)i;
        p.state[i] = st ? st[i] : 0;
        p.structure[i] = sid ? sid[i] : -1;
        p.type[i] = type ? type[i] : 0;
    }
    /* in the order of the appended block: point data, cell data, points, cells */
    const size_t d = n * sizeof(double);
    struct array a[] = {
        { "id", "Int64", 1, p.ids, n * sizeof *p.ids },
        { "x", "Float64", 1, x, d },
        { "y", "Float64", 1, y, d },
        { "u", "Float64", 1, taxis_sim_density(sim), d },
        { "h", "Float64", 1, taxis_sim_zone_radius(sim), d },
        { "vx", "Float64", 1, vx, d },
        { "vy", "Float64", 1, vy, d },
        { "ax", "Float64", 1, ax, d },
        { "ay", "Float64", 1, ay, d },
        { "state", "Int32", 1, p.state, n * sizeof *p.state },
        { "structure", "Int32", 1, p.structure, n * sizeof *p.structure },
        { "type", "Int32", 1, p.type, n * sizeof *p.type },
        { "weight", "Float64", 1, p.weight, nc * sizeof *p.weight },
        { "link", "UInt8", 1, p.is_link, nc },
        { NULL, "Float64", 3, p.points, 3 * d },
        { "connectivity", "Int64", 1, p.conn, (n + 2 * nl) * sizeof *p.conn },
        { "offsets", "Int64", 1, p.offsets, nc * sizeof *p.offsets },
        { "types", "UInt8", 1, p.types, nc },
    };
    enum { TYPE = 11, CELL_DATA = 2 };
    int point_data = TYPE + 1, na = (int)(sizeof a / sizeof a[0]);
    if (!type) { /* no type array: the ones after it move up */
        memmove(&a[TYPE], &a[TYPE + 1], (size_t)(na - TYPE - 1) * sizeof a[0]);
        point_data--;
        na--;
    }
    struct taxis_file tf;
    if (taxis_file_open(&tf, path, err, errlen)) {
        particle_arrays_free(&p);
        return -1;
    }
    FILE *f = tf.f;
    uint64_t off = 0;
    file_header(f, "UnstructuredGrid");
    fprintf(f, "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", n, nc);
    fputs("    <PointData Scalars=\"u\">\n", f);
    array_tags(f, a, point_data, &off);
    fputs("    </PointData>\n    <CellData Scalars=\"weight\">\n", f);
    array_tags(f, a + point_data, CELL_DATA, &off);
    fputs("    </CellData>\n    <Points>\n", f);
    array_tags(f, a + point_data + CELL_DATA, 1, &off);
    fputs("    </Points>\n    <Cells>\n", f);
    array_tags(f, a + point_data + CELL_DATA + 1, 3, &off);
    fputs("    </Cells>\n    </Piece>\n  </UnstructuredGrid>\n", f);
    appended(f, a, na);
    particle_arrays_free(&p);
    return taxis_file_commit(&tf, err, errlen);
}

static int write_signal(const char *path, const struct taxis_sim *sim, char *err, size_t errlen)
{
    int P;
    const double *sig = taxis_sim_signal(sim, &P);
    const double half = taxis_sim_scene(sim)->model.half_width,
                 delta = taxis_model_patch_size(&taxis_sim_scene(sim)->model);
    const size_t np = (size_t)P * (size_t)P;
    const struct array a[] = { { "signal", "Float64", 1, sig, np * sizeof *sig } };
    struct taxis_file tf;
    if (taxis_file_open(&tf, path, err, errlen)) return -1;
    FILE *f = tf.f;
    uint64_t off = 0;
    file_header(f, "ImageData");
    /* extents count points: P x P cells need 0..P; the patch index
     * iy * P + ix is VTK's cell order (x fastest) */
    fprintf(f,
            "  <ImageData WholeExtent=\"0 %d 0 %d 0 0\" Origin=\"%.17g %.17g 0\" "
            "Spacing=\"%.17g %.17g 1\">\n    <Piece Extent=\"0 %d 0 %d 0 0\">\n",
            P, P, -half, -half, delta, delta, P, P);
    fputs("    <CellData Scalars=\"signal\">\n", f);
    array_tags(f, a, 1, &off);
    fputs("    </CellData>\n    </Piece>\n  </ImageData>\n", f);
    appended(f, a, 1);
    return taxis_file_commit(&tf, err, errlen);
}

static int write_structures(const char *path, const struct taxis_sim *sim, char *err, size_t errlen)
{
    const size_t ns = taxis_detect_structure_count(taxis_sim_detect(sim));
    const struct taxis_structure *st = taxis_detect_structures(taxis_sim_detect(sim));
    double *pts = malloc((3 * ns + 1) * sizeof *pts), *area = malloc((ns + 1) * sizeof *area);
    double *mean = malloc((ns + 1) * sizeof *mean), *max = malloc((ns + 1) * sizeof *max);
    int64_t *id = malloc((ns + 1) * sizeof *id), *members = malloc((ns + 1) * sizeof *members);
    int64_t *birth = malloc((ns + 1) * sizeof *birth), *conn = malloc((ns + 1) * sizeof *conn);
    int64_t *offs = malloc((ns + 1) * sizeof *offs);
    int rc = -1;
    if (!pts || !area || !mean || !max || !id || !members || !birth || !conn || !offs) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto end;
    }
    for (size_t k = 0; k < ns; k++) {
        pts[3 * k] = st[k].cx;
        pts[3 * k + 1] = st[k].cy;
        pts[3 * k + 2] = 0.0;
        id[k] = st[k].id;
        members[k] = st[k].members;
        area[k] = st[k].area;
        mean[k] = st[k].mean_weight;
        max[k] = st[k].max_weight;
        birth[k] = st[k].birth_step;
        conn[k] = (int64_t)k;
        offs[k] = (int64_t)k + 1;
    }
    const size_t d = ns * sizeof(double), l = ns * sizeof(int64_t);
    const struct array a[] = {
        { "id", "Int64", 1, id, l },
        { "members", "Int64", 1, members, l },
        { "area", "Float64", 1, area, d },
        { "mean_weight", "Float64", 1, mean, d },
        { "max_weight", "Float64", 1, max, d },
        { "birth_step", "Int64", 1, birth, l },
        { NULL, "Float64", 3, pts, 3 * d },
        { "connectivity", "Int64", 1, conn, l },
        { "offsets", "Int64", 1, offs, l },
    };
    struct taxis_file tf;
    if (taxis_file_open(&tf, path, err, errlen)) goto end;
    FILE *f = tf.f;
    uint64_t off = 0;
    file_header(f, "PolyData");
    fprintf(f,
            "  <PolyData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" "
            "NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
            ns, ns);
    fputs("    <PointData Scalars=\"members\">\n", f);
    array_tags(f, a, 6, &off);
    fputs("    </PointData>\n    <Points>\n", f);
    array_tags(f, a + 6, 1, &off);
    fputs("    </Points>\n    <Verts>\n", f);
    array_tags(f, a + 7, 2, &off);
    fputs("    </Verts>\n    </Piece>\n  </PolyData>\n", f);
    appended(f, a, 9);
    rc = taxis_file_commit(&tf, err, errlen);
end:
    free(pts);
    free(area);
    free(mean);
    free(max);
    free(id);
    free(members);
    free(birth);
    free(conn);
    free(offs);
    return rc;
}

/* The three kinds of VTK file: a dump's folder file and the collection
 * that lists them (rows of the run folder's table, io/runfiles.h). */
static const struct {
    enum taxis_runfile_id step, collection;
} kinds[] = {
    { TAXIS_RUNFILE_DUMP_VTU, TAXIS_RUNFILE_PARTICLES_PVD },
    { TAXIS_RUNFILE_SIGNAL_VTI, TAXIS_RUNFILE_SIGNAL_PVD },
    { TAXIS_RUNFILE_STRUCTURES_VTP, TAXIS_RUNFILE_STRUCTURES_PVD },
};

/* DIR/NAME.pvd: every dump from step 0 to this one. */
static int write_collection(const char *dir, int k, const struct taxis_sim *sim, long every, char *err,
                            size_t errlen)
{
    char path[TAXIS_FILE_MAX], name[128];
    if (taxis_runfile_path(path, sizeof path, dir, kinds[k].collection, 0))
        return snprintf(err, errlen, "%s: path too long", dir), -1;
    struct taxis_file tf;
    if (taxis_file_open(&tf, path, err, errlen)) return -1;
    fputs("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n", tf.f);
    for (long s = 0; s <= taxis_sim_steps_done(sim); s += every)
        if (taxis_runfile_name(name, sizeof name, kinds[k].step, s) == 0)
            fprintf(tf.f, "    <DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n",
                    s * taxis_sim_scene(sim)->model.dt, name);
    fputs("  </Collection>\n</VTKFile>\n", tf.f);
    return taxis_file_commit(&tf, err, errlen);
}

int taxis_vtk_dump(const char *dir, const struct taxis_sim *sim, long dump_every, char *err, size_t errlen)
{
    const int nkinds = taxis_sim_detect(sim) ? 3 : 2;
    char sub[TAXIS_DIR_MAX], path[1200];
    for (int k = 0; k < nkinds; k++) {
        if (taxis_runfile_path(sub, sizeof sub, dir, taxis_runfiles[kinds[k].step].in, 0) ||
            taxis_runfile_path(path, sizeof path, dir, kinds[k].step, taxis_sim_steps_done(sim)))
            return snprintf(err, errlen, "%s: path too long", dir), -1;
        if (taxis_mkdirs(sub, err, errlen)) return -1;
        int rc = k == 0   ? write_particles(path, sim, err, errlen)
                 : k == 1 ? write_signal(path, sim, err, errlen)
                          : write_structures(path, sim, err, errlen);
        if (rc != 0 || write_collection(dir, k, sim, dump_every, err, errlen) != 0) return -1;
    }
    return 0;
}
