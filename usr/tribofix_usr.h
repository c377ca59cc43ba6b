/* TriboFIX user-hook ABI: the one door into the solver.
 *
 * This C header is the bottom layer of TriboFIX. Case plugins (usr_*.cpp, usr_*.f90 in a case
 * folder), built-in modules (electrostatics/) and Fortran user code (through usr/tribofix_usr.f90)
 * see the solver only through what is declared here.
 *
 * Hooks keep MFIX's names and call points (mfix.md §2.1); a plugin exports any subset of them,
 * missing ones are no-ops:
 *   tfx_usr0   once, after initial conditions, before the time loop        (MFIX USR0)
 *   tfx_usr1   once per fluid time step, at its start                      (MFIX USR1)
 *   tfx_usr2   every outer (SIMPLE) iteration of the fluid solver          (MFIX USR2)
 *   tfx_usr3   once, after the time loop                                   (MFIX USR3)
 *   tfx_usr0_des .. tfx_usr3_des  the DES call points (mfix.md §5.6)
 * Each hook receives the run context; accessors below read from it. A hook reports failure with
 * tfx_fail(), which stops the run cleanly after the hook returns (no exception crosses the ABI).
 *
 * ABI version: bump TFX_ABI_VERSION whenever a declaration here changes incompatibly. The plugin
 * build adds a stamp exporting tfx_plugin_abi_version(); the loader refuses a mismatching plugin.
 */
#ifndef TRIBOFIX_USR_H
#define TRIBOFIX_USR_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TFX_ABI_VERSION 2

/* ---- keyword descriptions (the registry's row type; modules and plugins may add rows) ---- */

typedef enum {
  TFX_KW_REAL = 1,
  TFX_KW_INTEGER = 2,
  TFX_KW_LOGICAL = 3,
  TFX_KW_STRING = 4
} tfx_keyword_type;

typedef enum {
  TFX_KW_IMPLEMENTED = 0,     /* read and acted on by TriboFIX */
  TFX_KW_IGNORED = 1,         /* an MFIX keyword accepted without effect; a warning says why (note) */
  TFX_KW_DEPRECATED = 2,      /* removed from MFIX; error, note names the replacement */
  TFX_KW_NOT_IMPLEMENTED = 3, /* an MFIX keyword TriboFIX does not implement; error */
  TFX_KW_TRIBOFIX = 4         /* a TriboFIX keyword MFIX does not have; read and acted on */
} tfx_keyword_status;

enum {
  TFX_KW_KEEP_CASE = 1, /* string value keeps its case (MFIX upper-cases all others) */
  TFX_KW_REQUIRED = 2   /* must be given (element 1 for arrays) */
};

/* One keyword. All strings are static. Field order matters for C++20 designated initializers. */
typedef struct {
  const char* name;          /* upper case, e.g. "IC_EP_S" */
  tfx_keyword_type type;
  const char* shape;         /* index ranges, "" scalar, "1:500", "1:500,1:10", "0:10" */
  const char* unit;          /* SI unit ("m", "kg/m^3", "s"), "1" dimensionless, "" none */
  const char* default_value; /* MFIX syntax, one value for all elements or one per element in
                                fill order; NULL = UNDEFINED (MFIX's notion) */
  const char* range;         /* numeric range "[0,1]", "(0,)", "[10,)"; "" = any */
  const char* allowed;       /* string values "NEW|RESTART_1|RESTART_2"; "" = any */
  const char* category;      /* "run control", "geometry", "dem", ... */
  const char* doc;           /* one line */
  tfx_keyword_status status;
  const char* note;          /* deprecated: replacement; ignored/not implemented: why */
  int flags;                 /* TFX_KW_KEEP_CASE | TFX_KW_REQUIRED */
  const char* accepted;      /* TFX_KW_IGNORED only: the values TriboFIX already behaves as
                                ("'.FALSE.'", "'NONE'", '|' separated, mfix.dat syntax); any other
                                value is an error, since it asks for a model TriboFIX lacks.
                                NULL = every value is accepted (with the warning). */
} tfx_keyword_spec;

/* ---- the run context ---- */

typedef struct tfx_context tfx_context; /* opaque */

/* Status codes of accessors. */
enum {
  TFX_OK = 0,
  TFX_UNDEFINED = 1,     /* keyword known but has no value and no default */
  TFX_UNKNOWN = 2,       /* no such keyword or index out of range */
  TFX_WRONG_TYPE = 3,    /* keyword is of another type */
  TFX_TRUNCATED = 4      /* string did not fit the buffer (it is NUL-terminated anyway) */
};

/* Simulation state. */
double tfx_time(const tfx_context* ctx);   /* current simulated time, s */
double tfx_dt(const tfx_context* ctx);     /* current fluid time step, s */
double tfx_tstop(const tfx_context* ctx);  /* TSTOP, s */
long tfx_nstep(const tfx_context* ctx);    /* fluid steps taken so far */
int tfx_outer_iteration(const tfx_context* ctx); /* 1-based in usr2, 0 elsewhere */
void tfx_gravity(const tfx_context* ctx, double g[3]); /* m/s^2 */

/* Identity and files. Returned strings live as long as the run. */
const char* tfx_run_name(const tfx_context* ctx);
const char* tfx_run_dir(const tfx_context* ctx);  /* directory outputs are written to */
const char* tfx_case_dir(const tfx_context* ctx); /* directory of the input file */

/* Keyword values as resolved for the run (file, then overrides, then defaults).
 * i, j, k are the MFIX indices (unused ones ignored); name is case-insensitive. */
int tfx_keyword_real(const tfx_context* ctx, const char* name, int i, int j, int k, double* value);
int tfx_keyword_integer(const tfx_context* ctx, const char* name, int i, int j, int k, long* value);
int tfx_keyword_logical(const tfx_context* ctx, const char* name, int i, int j, int k, int* value);
int tfx_keyword_string(const tfx_context* ctx, const char* name, int i, int j, int k, char* buffer,
                       size_t buffer_size);
/* USR_C(i), MFIX's user constants (i = 1..500). */
int tfx_usr_c(const tfx_context* ctx, int i, double* value);

/* Messages: level 0 error, 1 warning, 2 status, 3 info (as MFIX's -l levels). Goes to the
 * console (filtered by -l) and to RUN_NAME.LOG. */
void tfx_log(const tfx_context* ctx, int level, const char* message);
/* Input problems found by a module's validate function (ModuleEntry::validate): reported as
 * "file:line: KEYWORD: message" with the line where the keyword (element index, 0 = scalar or
 * element 1) was given, all at once before the run starts. Outside validation: TFX_UNKNOWN. */
int tfx_input_error(tfx_context* ctx, const char* keyword, int index, const char* message);
int tfx_input_warning(tfx_context* ctx, const char* keyword, int index, const char* message);
/* A hook's failure: the run stops after the hook returns, with this message, exit code 1. */
void tfx_fail(tfx_context* ctx, const char* message);
/* Ask for a clean stop at the end of the current step (as the MFIX.STOP file does). */
void tfx_request_stop(tfx_context* ctx, const char* reason);

/* ---- particles (DEM runs; count 0 otherwise) ----
 * Columns are named: "x" "y" "z" "vx" "vy" "vz" "wx" "wy" "wz" "fx" "fy" "fz" "tx" "ty" "tz"
 * "radius" "mass" "inverse_mass" "inverse_inertia", plus runtime columns added by modules or by
 * DES_USR_VAR_SIZE ("des_usr_var(1)" ...). Pointers stay valid until the next neighbour rebuild
 * (which may re-sort particles): fetch them again in every hook call. In usr1_des, add forces
 * to "fx".."fz" (and torques to "tx".."tz"): they are integrated right after. */
size_t tfx_particle_count(const tfx_context* ctx);
double* tfx_particle_column(tfx_context* ctx, const char* name);       /* NULL: no such column */
const int64_t* tfx_particle_ids(const tfx_context* ctx);     /* global ids, 1-based */
const int64_t* tfx_particle_phases(const tfx_context* ctx);  /* solids phase, 1-based */
/* Adds a real column (no-op returning 0 if it exists); call when created, in usr0 or usr0_des.
 * Before the particles exist (a module being created) the column is added when they are loaded.
 * 0 = ok. Columns follow the particles through output and restart. */
int tfx_particle_add_column(tfx_context* ctx, const char* name, double initial_value);
double tfx_dtsolid(const tfx_context* ctx); /* current DEM substep, s (0 without DEM) */
double tfx_des_time(const tfx_context* ctx); /* time at the current DEM substep, s */

/* ---- contact events (what tribocharging needs; MFIX has no such hook) ----
 * Delivered once per DEM substep, after the contact forces, as one array: every contact that
 * began, continued or ended in that substep. j_id < 0 means a wall: -1..-6 are the box faces
 * x-, x+, y-, y+, z-, z+ (a wall BC region adds its own number). */
enum { TFX_CONTACT_BEGIN = 0, TFX_CONTACT_ONGOING = 1, TFX_CONTACT_END = 2 };
typedef struct {
  int kind;              /* TFX_CONTACT_BEGIN / _ONGOING / _END */
  int wall;              /* 0 for particle-particle, else the wall number (1..) */
  int64_t i_id, j_id;    /* global ids; j_id = -wall for walls */
  size_t i, j;           /* current indices into the particle columns (j unused for walls) */
  double overlap;        /* m, > 0 in contact (last value for END) */
  double max_overlap;    /* m, largest overlap of this contact so far */
  double normal[3];      /* unit normal from i to j (into the wall) */
  double relative_velocity[3]; /* of i relative to j at the contact point, m/s */
  double previous_max_overlap; /* m, max_overlap before this substep (0 at BEGIN): the contact's
                                  largest overlap grew by max_overlap - previous_max_overlap */
} tfx_contact_event;
typedef void (*tfx_contact_hook_fn)(tfx_context* ctx, const tfx_contact_event* events, size_t count);
/* A case plugin receives them by exporting this hook (then the DEM collects events; without it,
 * and without a module that wants them, it does not). */
void tfx_usr_contact_des(tfx_context* ctx, const tfx_contact_event* events, size_t count);

/* ---- user drag law (DRAG_TYPE = 'USER_DRAG'; MFIX usr_drag.f, DRAG_USR) ----
 * A case plugin supplies the gas-particle drag law by exporting tfx_usr_drag. It is called for
 * every particle whenever the drag is evaluated (the gas side once per outer iteration, the
 * particle side every DEM substep unless DES_EXPLICITLY_COUPLED), with the values at the
 * particle: ep_g gas volume fraction (1), mu_g (Pa s), rho_g (kg/m3), vrel = |u_g - v_p| (m/s),
 * d_p diameter (m), rho_p particle density (kg/m3), u_g the gas velocity at the particle (m/s),
 * particle the index into the particle columns, phase the 1-based solids phase. It writes to
 * *dga MFIX's lDgA = beta / eps_s in kg m^-3 s^-1: the drag force on the particle is
 * dga * V_p * (u_g - v_p) (V_p the particle volume), its reaction goes to the gas. Wen & Yu, for
 * example: dga = 3/4 C_d ep_g rho_g vrel ep_g^-2.65 / d_p. DRAG_TYPE = 'USER_DRAG' without a
 * plugin exporting it stops the run before the first step; a non-finite *dga stops the run
 * naming the particle. Optional: a plugin without it is fine for every other DRAG_TYPE. */
typedef void (*tfx_drag_hook_fn)(tfx_context* ctx, size_t particle, int64_t phase, double ep_g, double mu_g,
                                 double rho_g, double vrel, double d_p, double rho_p, const double u_g[3],
                                 double* dga);
void tfx_usr_drag(tfx_context* ctx, size_t particle, int64_t phase, double ep_g, double mu_g, double rho_g,
                  double vrel, double d_p, double rho_p, const double u_g[3], double* dga);

/* ---- run facts ---- */
int tfx_restarted(const tfx_context* ctx); /* 1 when this run continues from a restart file */

/* ---- DEM domain and walls ----
 * The box, and the walls particles collide with (box faces and wall BC regions), as planes
 * normal to an axis. Wall numbers are those of the contact events. */
typedef struct {
  int number;          /* 1..6 box faces x-, x+, y-, y+, z-, z+; BC regions above */
  int axis;            /* 0 x, 1 y, 2 z */
  double position;     /* plane coordinate along axis, m */
  double inward;       /* +1: the domain is on the positive side of the plane, -1 otherwise */
} tfx_wall;
void tfx_domain_box(const tfx_context* ctx, double lo[3], double hi[3]); /* m; zeros without DEM */
size_t tfx_wall_count(const tfx_context* ctx);
int tfx_wall_info(const tfx_context* ctx, size_t index, tfx_wall* wall); /* TFX_OK or TFX_UNKNOWN */

/* ---- charge on the walls ----
 * Each wall is divided into the cells of the case's grid (IMAX/JMAX/KMAX over the box; one cell
 * per face without a grid). Tribocharging deposits the charge a wall gains at the cell under the
 * contact point; field models read every cell's centre (on the wall plane) and charge. The core
 * keeps it through restarts. Several ranks: each rank deposits its owned particles' transfers;
 * tfx_wall_charge_cells and tfx_wall_charge_total are then COLLECTIVE (they first add every rank's
 * deposits since the last call into the field, which is the same on every rank). */
int tfx_wall_charge_add(tfx_context* ctx, int wall_number, const double point[3], double charge); /* TFX_OK/UNKNOWN */
size_t tfx_wall_charge_cells(const tfx_context* ctx, const double** centres_xyz, const double** charges);
double tfx_wall_charge_total(const tfx_context* ctx); /* C */

/* ---- pair lists (for pair forces beyond contact range) ----
 * tfx_pair_list_open (in usr0 or when the module is created: once) asks for every pair with
 * centre distance < r_i + r_j + range; returns a handle >= 0, or -1 when range is not finite
 * and >= 0 or the run has no DEM. tfx_pair_list_get gives the current list as a half list in
 * CSR form: the partners of particle i are partners[offsets[i] .. offsets[i+1]) (each pair once,
 * indices into the particle columns). It may hold more pairs than asked (a rebuild margin):
 * test the distance. Valid until the next substep. Returns the pair count, or 0 on a bad handle.
 * Several ranks: the list holds owned and ghost rows, and the ghosts cover range (the ghost
 * distance becomes at least 2 r_max + range + skin); opened in usr0 it is COLLECTIVE (the ghosts
 * are rebuilt, which re-orders the rows: fetch the columns again). */
int tfx_pair_list_open(tfx_context* ctx, double range);
size_t tfx_pair_list_get(tfx_context* ctx, int handle, const uint32_t** offsets, const uint32_t** partners);

/* ---- several MPI ranks (mpirun -np N tribofix; docs/parallel.md "Electrostatics on N ranks") ----
 * On N ranks each rank's particle columns hold its OWNED particles, rows [0, owned), followed by
 * ghost copies of foreign particles near its part of the domain. A module computes pair forces
 * over pairs with an owned particle (ghost-ghost pairs can be skipped) and per-particle sums over
 * owned rows only; what it writes to ghost rows is thrown away unless sent to the owner with
 * tfx_particle_reverse_add or tfx_particle_reverse_column (their x, v, omega and the columns
 * asked for with tfx_particle_refresh_column are overwritten from their owners after every
 * substep). On one rank: owned = all, the reductions are no-ops, nothing else changes.
 * Functions marked COLLECTIVE must be called on every rank at the same point (same hook, same
 * decision), else the run hangs. */
int tfx_rank(const tfx_context* ctx);        /* this rank, 0-based (0 on one rank) */
int tfx_rank_count(const tfx_context* ctx);  /* number of ranks (1 without mpirun) */
size_t tfx_owned_particle_count(const tfx_context* ctx); /* rows [0, owned) are this rank's own */
/* COLLECTIVE: values[0..n) replaced by their sum / maximum over the ranks, the same bits on every
 * rank (reduced on rank 0, then broadcast). TFX_OK; a no-op on one rank. */
int tfx_allreduce_sum(tfx_context* ctx, double* values, size_t n);
int tfx_allreduce_max(tfx_context* ctx, double* values, size_t n);
/* The column's ghost copies are refreshed from their owners after every substep (partners read
 * it: "charge"). Call when the module is created or in usr0 (before the first substep); TFX_OK,
 * TFX_UNKNOWN for no such column. A no-op on one rank. */
int tfx_particle_refresh_column(tfx_context* ctx, const char* name);
/* 1 when the rank that owns particle `own` computes its pair with the ghost `ghost` (their ids,
 * distinct), 0 when the ghost's owner does: for every pair exactly one of the two calls
 * (own, ghost) and (ghost, own) gives 1. A hash of the pair's ids picks the lower or the higher
 * id's side, so the pairs along a rank boundary split about evenly between its two ranks. (The
 * lower id alone gives most of them to one rank wherever ids grow across the boundary: the
 * seeded lattice numbers its particles layer by layer, and on the settled 10^5-particle bed of
 * bench/dem_mpi_scaling at 2 ranks (METIS) the rank below listed 7556 cross-rank pairs and the
 * one above 2125; with the hash, 4843 and 4838: counted once with a temporary counter at the
 * list build, not in the code.) */
static inline int tfx_computes_cross_pair(int64_t own, int64_t ghost) {
  const uint64_t lo = (uint64_t)(own < ghost ? own : ghost), hi = (uint64_t)(own < ghost ? ghost : own);
  uint64_t h = lo * UINT64_C(0x9E3779B97F4A7C15) + hi; /* splitmix64's finaliser of the two ids */
  h = (h ^ (h >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  h = (h ^ (h >> 27)) * UINT64_C(0x94D049BB133111EB);
  h ^= h >> 31;
  return (h >> 63) ? own > ghost : own < ghost;
}
/* Pairs of an owned particle and a ghost are computed on one rank only, the one where
 * tfx_computes_cross_pair(owned id, ghost id) is 1 (the DEM's contacts and their contact events;
 * a module's own pair sweep may use the same rule, or any rule both ranks apply alike), unless the
 * deck sets DES_CROSS_RANK_PAIRS = 'TWICE' (read it with tfx_keyword_string): then both ranks
 * see such a pair and each keeps its own particle's share. With 'ONCE' (the default) what the
 * pair gives the ghost reaches its owner through one of these two: */
/* COLLECTIVE: each ghost row's values of the named columns are added to its owner's row (in
 * source-rank order: the same sums in every run), then the ghost rows are set to 0 (a pair
 * force sweep's reactions on ghosts). TFX_OK, TFX_UNKNOWN for no such column; a no-op on one
 * rank. */
int tfx_particle_reverse_add(tfx_context* ctx, const char* const* names, size_t count);
/* In every substep, what the module wrote to the column's ghost rows during the contact events
 * (a charge transfer to a partner held as a ghost) is added to the owners' rows in the DEM's
 * reverse message, before usr1_des, and the ghost rows are set to 0; the module applies and
 * clears the owned rows itself (usr2_des). Call when the module is created or in usr0; TFX_OK,
 * TFX_UNKNOWN for no such column. A no-op on one rank. */
int tfx_particle_reverse_column(tfx_context* ctx, const char* name);

/* ---- monitor columns ----
 * A module adds its own columns to RUN_NAME_monitor.csv: declare them before the run starts
 * (when the module is created; the file's header is written before usr0), then set a value
 * whenever it changes; each row writes the last value set. Names: no ',' '"' or line break. */
int tfx_monitor_add(tfx_context* ctx, const char* name);                 /* TFX_OK or TFX_UNKNOWN */
int tfx_monitor_set(tfx_context* ctx, const char* name, double value);   /* TFX_OK or TFX_UNKNOWN */

/* ---- reference physics (tests, tutorials; far too slow for a production pair loop) ----
 * The exact electrostatic force between two charged dielectric spheres by multipole
 * re-expansion (physics.md §4; truncation doubled until |dF/F| < 1e-8). SI: radii m, charges C,
 * relative permittivities (HUGE_VAL = conductor), centre distance h >= a1 + a2, m. Positive =
 * repulsion. TFX_OK, or TFX_UNKNOWN for bad input; *converged = 0 if the series did not converge. */
int tfx_exact_two_sphere_force(double a1, double a2, double q1, double q2, double k1, double k2, double h,
                               double* force, int* converged);

/* Hook signature. */
typedef void (*tfx_hook_fn)(tfx_context* ctx);

/* Exported by every plugin (the plugin build adds it): must return TFX_ABI_VERSION. */
int tfx_plugin_abi_version(void);

#ifdef __cplusplus
}
#endif

#endif /* TRIBOFIX_USR_H */
