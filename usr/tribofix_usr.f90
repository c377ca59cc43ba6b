! TriboFIX user hooks in Fortran: the mirror of usr/tribofix_usr.h.
!
! HOW TO WRITE A HOOK
!   Put one or more files named usr_*.f90 (or usr_*.F90, preprocessed) in the case folder and
!   set CALL_USR = .T. in mfix.dat. The solver compiles them into libtribofix_usr.so in the run
!   folder at start-up (log: usr_build.log) and calls the hooks it finds. A hook is a subroutine
!   with a C name taken from the list below and the run context as its only argument, by value:
!
!     subroutine usr1(ctx) bind(C, name="tfx_usr1")
!       use tribofix_usr
!       type(c_ptr), value :: ctx
!       real(c_double) :: a
!       a = tfx_usr_c_value(ctx, 1)               ! USR_C(1); stops the run if undefined
!       if (tfx_time(ctx) > 0.5d0) call tfx_log_f(ctx, TFX_LOG_STATUS, "past half time")
!     end subroutine
!
!   Hook names (MFIX call points, see tribofix_usr.h): tfx_usr0 (once, before the time loop),
!   tfx_usr1 (start of every fluid step), tfx_usr2 (every outer iteration), tfx_usr3 (once, after
!   the time loop), tfx_usr0_des .. tfx_usr3_des (the DES call points). Any subset may be given.
!   The Fortran subroutine name is free (usr1 above); only the bind(C) name matters. Put hooks at
!   module level or as external subroutines, not as internal (contained) procedures.
!
! RULES OF THE DOOR
!   * Never STOP or ERROR STOP in a hook: that kills every MPI rank without a restart file. Call
!     tfx_fail_f(ctx, "why") and return; the solver stops cleanly after the hook.
!   * State kept between hooks goes in module variables (save); there is one run per process.
!   * Strings passed to the raw bind(C) interfaces must end in c_null_char; the *_f wrappers add
!     it (and trim trailing blanks) for you, and return C strings as allocatable characters.
!
! Everything here is an interface to C functions defined by the solver (libtribofix.so) or a thin
! wrapper around them; no solver state lives in Fortran.
module tribofix_usr
  use, intrinsic :: iso_c_binding
  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
  implicit none
  private

  ! Re-exported so that `use tribofix_usr` alone is enough to declare a hook.
  public :: c_ptr, c_double, c_int, c_long, c_size_t, c_char, c_null_char, c_null_ptr, c_associated

  ! ---- constants of tribofix_usr.h (keep in sync; the tests compare TFX_ABI_VERSION) ----
  integer(c_int), parameter, public :: TFX_ABI_VERSION = 2

  integer(c_int), parameter, public :: TFX_KW_REAL = 1, TFX_KW_INTEGER = 2, TFX_KW_LOGICAL = 3, &
                                       TFX_KW_STRING = 4
  integer(c_int), parameter, public :: TFX_KW_IMPLEMENTED = 0, TFX_KW_IGNORED = 1, &
                                       TFX_KW_DEPRECATED = 2, TFX_KW_NOT_IMPLEMENTED = 3, &
                                       TFX_KW_TRIBOFIX = 4
  integer(c_int), parameter, public :: TFX_KW_KEEP_CASE = 1, TFX_KW_REQUIRED = 2

  ! Accessor status codes.
  integer(c_int), parameter, public :: TFX_OK = 0, TFX_UNDEFINED = 1, TFX_UNKNOWN = 2, &
                                       TFX_WRONG_TYPE = 3, TFX_TRUNCATED = 4

  ! Log levels of tfx_log (the C header uses the bare numbers, as MFIX's -l levels).
  integer(c_int), parameter, public :: TFX_LOG_ERROR = 0, TFX_LOG_WARNING = 1, &
                                       TFX_LOG_STATUS = 2, TFX_LOG_INFO = 3

  ! tfx_keyword_spec, field for field (C enums are int). No accessor takes it yet; it is here so
  ! that a Fortran module can describe keywords with the same row type as C++ modules.
  type, bind(C), public :: tfx_keyword_spec
    type(c_ptr) :: name = c_null_ptr
    integer(c_int) :: value_type = 0      ! C field `type`: TFX_KW_REAL ...
    type(c_ptr) :: shape = c_null_ptr
    type(c_ptr) :: unit = c_null_ptr
    type(c_ptr) :: default_value = c_null_ptr
    type(c_ptr) :: range = c_null_ptr
    type(c_ptr) :: allowed = c_null_ptr
    type(c_ptr) :: category = c_null_ptr
    type(c_ptr) :: doc = c_null_ptr
    integer(c_int) :: status = 0          ! TFX_KW_IMPLEMENTED ...
    type(c_ptr) :: note = c_null_ptr
    integer(c_int) :: flags = 0           ! TFX_KW_KEEP_CASE, TFX_KW_REQUIRED
    type(c_ptr) :: accepted = c_null_ptr  ! TFX_KW_IGNORED: the harmless values
  end type tfx_keyword_spec

  ! tfx_contact_event, field for field: what a plugin's tfx_usr_contact_des receives, e.g.
  !   subroutine tfx_usr_contact_des(ctx, events, count) bind(C, name="tfx_usr_contact_des")
  !     type(c_ptr), value :: ctx
  !     type(tfx_contact_event), intent(in) :: events(*)
  !     integer(c_size_t), value :: count
  ! Indices i, j are 0-based (C); ids are MFIX's 1-based global ids.
  integer(c_int), parameter, public :: TFX_CONTACT_BEGIN = 0, TFX_CONTACT_ONGOING = 1, &
                                       TFX_CONTACT_END = 2
  type, bind(C), public :: tfx_contact_event
    integer(c_int) :: kind = 0
    integer(c_int) :: wall = 0
    integer(c_int64_t) :: i_id = 0, j_id = 0
    integer(c_size_t) :: i = 0, j = 0
    real(c_double) :: overlap = 0, max_overlap = 0
    real(c_double) :: normal(3) = 0, relative_velocity(3) = 0
    real(c_double) :: previous_max_overlap = 0
  end type tfx_contact_event

  ! The user drag law (DRAG_TYPE = 'USER_DRAG', MFIX's DRAG_USR; see tribofix_usr.h): a plugin
  ! exports it as
  !   subroutine tfx_usr_drag(ctx, particle, phase, ep_g, mu_g, rho_g, vrel, d_p, rho_p, u_g, dga) &
  !       bind(C, name="tfx_usr_drag")
  !     type(c_ptr), value :: ctx
  !     integer(c_size_t), value :: particle      ! 0-based index into the particle columns
  !     integer(c_int64_t), value :: phase        ! 1-based solids phase
  !     real(c_double), value :: ep_g, mu_g, rho_g, vrel, d_p, rho_p
  !     real(c_double), intent(in) :: u_g(3)      ! gas velocity at the particle, m/s
  !     real(c_double), intent(out) :: dga        ! MFIX lDgA = beta/eps_s, kg m^-3 s^-1
  ! (the abstract interface tfx_drag_hook_fn below has this signature).

  ! The hook signature (tfx_hook_fn), e.g. for procedure(tfx_hook_fn), pointer :: p.
  abstract interface
    subroutine tfx_hook_fn(ctx) bind(C)
      import :: c_ptr
      type(c_ptr), value :: ctx
    end subroutine tfx_hook_fn
    subroutine tfx_drag_hook_fn(ctx, particle, phase, ep_g, mu_g, rho_g, vrel, d_p, rho_p, u_g, dga) bind(C)
      import :: c_ptr, c_size_t, c_int64_t, c_double
      type(c_ptr), value :: ctx
      integer(c_size_t), value :: particle
      integer(c_int64_t), value :: phase
      real(c_double), value :: ep_g, mu_g, rho_g, vrel, d_p, rho_p
      real(c_double), intent(in) :: u_g(3)
      real(c_double), intent(out) :: dga
    end subroutine tfx_drag_hook_fn
  end interface
  public :: tfx_hook_fn, tfx_drag_hook_fn

  ! ---- the C API, one interface per function of tribofix_usr.h ----
  public :: tfx_time, tfx_dt, tfx_tstop, tfx_nstep, tfx_outer_iteration, tfx_gravity
  public :: tfx_run_name, tfx_run_dir, tfx_case_dir
  public :: tfx_keyword_real, tfx_keyword_integer, tfx_keyword_logical, tfx_keyword_string
  public :: tfx_usr_c, tfx_log, tfx_fail, tfx_request_stop, tfx_plugin_abi_version
  public :: tfx_particle_count, tfx_particle_column, tfx_particle_ids, tfx_particle_phases
  public :: tfx_particle_add_column, tfx_dtsolid, tfx_des_time
  public :: tfx_particle_column_f, tfx_particle_add_column_f

  interface
    ! ---- particles (DEM runs; count 0 otherwise), see tribofix_usr.h ----
    function tfx_particle_count(ctx) bind(C, name="tfx_particle_count") result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: ctx
      integer(c_size_t) :: n
    end function tfx_particle_count

    function tfx_particle_column(ctx, name) bind(C, name="tfx_particle_column") result(p)
      import :: c_ptr, c_char
      type(c_ptr), value :: ctx
      character(kind=c_char), dimension(*), intent(in) :: name
      type(c_ptr) :: p
    end function tfx_particle_column

    function tfx_particle_ids(ctx) bind(C, name="tfx_particle_ids") result(p)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: p
    end function tfx_particle_ids

    function tfx_particle_phases(ctx) bind(C, name="tfx_particle_phases") result(p)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: p
    end function tfx_particle_phases

    function tfx_particle_add_column(ctx, name, initial_value) bind(C, name="tfx_particle_add_column") &
        result(status)
      import :: c_ptr, c_char, c_double, c_int
      type(c_ptr), value :: ctx
      character(kind=c_char), dimension(*), intent(in) :: name
      real(c_double), value :: initial_value
      integer(c_int) :: status
    end function tfx_particle_add_column

    function tfx_dtsolid(ctx) bind(C, name="tfx_dtsolid") result(dt)
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double) :: dt
    end function tfx_dtsolid

    function tfx_des_time(ctx) bind(C, name="tfx_des_time") result(t)
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double) :: t
    end function tfx_des_time

    function tfx_time(ctx) bind(C, name="tfx_time") result(t)
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double) :: t
    end function tfx_time

    function tfx_dt(ctx) bind(C, name="tfx_dt") result(dt)
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double) :: dt
    end function tfx_dt

    function tfx_tstop(ctx) bind(C, name="tfx_tstop") result(t)
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double) :: t
    end function tfx_tstop

    function tfx_nstep(ctx) bind(C, name="tfx_nstep") result(n)
      import :: c_ptr, c_long
      type(c_ptr), value :: ctx
      integer(c_long) :: n
    end function tfx_nstep

    function tfx_outer_iteration(ctx) bind(C, name="tfx_outer_iteration") result(n)
      import :: c_ptr, c_int
      type(c_ptr), value :: ctx
      integer(c_int) :: n
    end function tfx_outer_iteration

    subroutine tfx_gravity(ctx, g) bind(C, name="tfx_gravity")
      import :: c_ptr, c_double
      type(c_ptr), value :: ctx
      real(c_double), intent(out) :: g(3)
    end subroutine tfx_gravity

    ! The returned pointers are NUL-terminated C strings; see tfx_run_name_f and friends.
    function tfx_run_name(ctx) bind(C, name="tfx_run_name") result(p)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: p
    end function tfx_run_name

    function tfx_run_dir(ctx) bind(C, name="tfx_run_dir") result(p)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: p
    end function tfx_run_dir

    function tfx_case_dir(ctx) bind(C, name="tfx_case_dir") result(p)
      import :: c_ptr
      type(c_ptr), value :: ctx
      type(c_ptr) :: p
    end function tfx_case_dir

    ! name must end in c_null_char (the *_f wrappers below add it).
    function tfx_keyword_real(ctx, name, i, j, k, value) bind(C, name="tfx_keyword_real") &
        result(status)
      import :: c_ptr, c_char, c_int, c_double
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int), value :: i, j, k
      real(c_double), intent(out) :: value
      integer(c_int) :: status
    end function tfx_keyword_real

    function tfx_keyword_integer(ctx, name, i, j, k, value) bind(C, name="tfx_keyword_integer") &
        result(status)
      import :: c_ptr, c_char, c_int, c_long
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int), value :: i, j, k
      integer(c_long), intent(out) :: value
      integer(c_int) :: status
    end function tfx_keyword_integer

    ! value is a C int: nonzero = .TRUE.
    function tfx_keyword_logical(ctx, name, i, j, k, value) bind(C, name="tfx_keyword_logical") &
        result(status)
      import :: c_ptr, c_char, c_int
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int), value :: i, j, k
      integer(c_int), intent(out) :: value
      integer(c_int) :: status
    end function tfx_keyword_logical

    function tfx_keyword_string(ctx, name, i, j, k, buffer, buffer_size) &
        bind(C, name="tfx_keyword_string") result(status)
      import :: c_ptr, c_char, c_int, c_size_t
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: name(*)
      integer(c_int), value :: i, j, k
      character(kind=c_char), intent(out) :: buffer(*)
      integer(c_size_t), value :: buffer_size
      integer(c_int) :: status
    end function tfx_keyword_string

    function tfx_usr_c(ctx, i, value) bind(C, name="tfx_usr_c") result(status)
      import :: c_ptr, c_int, c_double
      type(c_ptr), value :: ctx
      integer(c_int), value :: i
      real(c_double), intent(out) :: value
      integer(c_int) :: status
    end function tfx_usr_c

    subroutine tfx_log(ctx, level, message) bind(C, name="tfx_log")
      import :: c_ptr, c_int, c_char
      type(c_ptr), value :: ctx
      integer(c_int), value :: level
      character(kind=c_char), intent(in) :: message(*)
    end subroutine tfx_log

    subroutine tfx_fail(ctx, message) bind(C, name="tfx_fail")
      import :: c_ptr, c_char
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: message(*)
    end subroutine tfx_fail

    subroutine tfx_request_stop(ctx, reason) bind(C, name="tfx_request_stop")
      import :: c_ptr, c_char
      type(c_ptr), value :: ctx
      character(kind=c_char), intent(in) :: reason(*)
    end subroutine tfx_request_stop

    ! Defined by the ABI stamp the plugin build adds (usr/plugin_stamp.c), not by users.
    function tfx_plugin_abi_version() bind(C, name="tfx_plugin_abi_version") result(v)
      import :: c_int
      integer(c_int) :: v
    end function tfx_plugin_abi_version
  end interface

  ! C library strlen, for C strings handed back by the solver.
  interface
    function c_strlen(s) bind(C, name="strlen") result(n)
      import :: c_ptr, c_size_t
      type(c_ptr), value :: s
      integer(c_size_t) :: n
    end function c_strlen
  end interface

  ! ---- Fortran-friendly wrappers ----
  public :: tfx_c_string, tfx_f_string
  public :: tfx_run_name_f, tfx_run_dir_f, tfx_case_dir_f
  public :: tfx_usr_c_value
  public :: tfx_keyword_real_f, tfx_keyword_integer_f, tfx_keyword_logical_f, tfx_keyword_string_f
  public :: tfx_get_keyword
  public :: tfx_log_f, tfx_fail_f, tfx_request_stop_f

  ! One name for all keyword types: status = tfx_get_keyword(ctx, "DT", dt)
  interface tfx_get_keyword
    module procedure tfx_keyword_real_f, tfx_keyword_integer_f, tfx_keyword_logical_f, &
                     tfx_keyword_string_f
  end interface tfx_get_keyword

contains

  ! Fortran string -> NUL-terminated C string; trailing blanks are dropped (Fortran pads).
  pure function tfx_c_string(s) result(c)
    character(len=*), intent(in) :: s
    character(kind=c_char, len=:), allocatable :: c
    c = trim(s) // c_null_char
  end function tfx_c_string

  ! C string (const char*) -> Fortran allocatable string; a null pointer gives "".
  function tfx_f_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), pointer :: chars(:)
    integer(c_size_t) :: n, m
    if (.not. c_associated(p)) then
      s = ""
      return
    end if
    n = c_strlen(p)
    call c_f_pointer(p, chars, [n])
    allocate (character(len=n) :: s)
    do m = 1, n
      s(m:m) = chars(m)
    end do
  end function tfx_f_string

  ! A particle column as a Fortran array (MFIX-like: des_pos_new(:,1) is column "x" here):
  ! real(c_double), pointer :: x(:);  call tfx_particle_column_f(ctx, "x", x). x is null when the
  ! column does not exist. Fetch again in every hook call (a neighbour rebuild may re-sort).
  subroutine tfx_particle_column_f(ctx, name, column)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    real(c_double), pointer, intent(out) :: column(:)
    type(c_ptr) :: p
    p = tfx_particle_column(ctx, tfx_c_string(name))
    if (c_associated(p)) then
      call c_f_pointer(p, column, [int(tfx_particle_count(ctx))])
    else
      nullify(column)
    end if
  end subroutine tfx_particle_column_f

  function tfx_particle_add_column_f(ctx, name, initial_value) result(status)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    real(c_double), intent(in) :: initial_value
    integer(c_int) :: status
    status = tfx_particle_add_column(ctx, tfx_c_string(name), initial_value)
  end function tfx_particle_add_column_f

  function tfx_run_name_f(ctx) result(s)
    type(c_ptr), intent(in) :: ctx
    character(len=:), allocatable :: s
    s = tfx_f_string(tfx_run_name(ctx))
  end function tfx_run_name_f

  ! Directory outputs are written to (no trailing slash is guaranteed either way).
  function tfx_run_dir_f(ctx) result(s)
    type(c_ptr), intent(in) :: ctx
    character(len=:), allocatable :: s
    s = tfx_f_string(tfx_run_dir(ctx))
  end function tfx_run_dir_f

  function tfx_case_dir_f(ctx) result(s)
    type(c_ptr), intent(in) :: ctx
    character(len=:), allocatable :: s
    s = tfx_f_string(tfx_case_dir(ctx))
  end function tfx_case_dir_f

  ! USR_C(i). Without `status`, an undefined or out-of-range constant fails the run (tfx_fail)
  ! so that a typo in mfix.dat cannot silently feed garbage to a hook; the value is then NaN.
  function tfx_usr_c_value(ctx, i, status) result(v)
    type(c_ptr), intent(in) :: ctx
    integer, intent(in) :: i
    integer, intent(out), optional :: status
    real(c_double) :: v
    integer(c_int) :: st
    character(len=96) :: msg
    st = tfx_usr_c(ctx, int(i, c_int), v)
    if (st /= TFX_OK) v = ieee_value(v, ieee_quiet_nan)
    if (present(status)) then
      status = st
    else if (st /= TFX_OK) then
      write (msg, '(a,i0,a)') "USR_C(", i, ") is not defined in the input (or out of 1..500)"
      call tfx_fail_f(ctx, msg)
    end if
  end function tfx_usr_c_value

  ! Keyword values by name (case-insensitive). Omitted indices are 1, as `KEY = value` in
  ! mfix.dat sets element 1; indices a keyword does not have are ignored. Result: TFX_OK, ...
  function tfx_keyword_real_f(ctx, name, value, i, j, k) result(status)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    real(c_double), intent(out) :: value
    integer, intent(in), optional :: i, j, k
    integer :: status
    status = tfx_keyword_real(ctx, tfx_c_string(name), idx(i), idx(j), idx(k), value)
  end function tfx_keyword_real_f

  ! A value that does not fit a default integer gives TFX_WRONG_TYPE (use tfx_keyword_integer
  ! with an integer(c_long) for such keywords).
  function tfx_keyword_integer_f(ctx, name, value, i, j, k) result(status)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    integer, intent(out) :: value
    integer, intent(in), optional :: i, j, k
    integer :: status
    integer(c_long) :: v
    status = tfx_keyword_integer(ctx, tfx_c_string(name), idx(i), idx(j), idx(k), v)
    value = 0
    if (status /= TFX_OK) return
    if (v > huge(value) .or. v < -huge(value)) then
      status = TFX_WRONG_TYPE
    else
      value = int(v)
    end if
  end function tfx_keyword_integer_f

  function tfx_keyword_logical_f(ctx, name, value, i, j, k) result(status)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    logical, intent(out) :: value
    integer, intent(in), optional :: i, j, k
    integer :: status
    integer(c_int) :: v
    v = 0
    status = tfx_keyword_logical(ctx, tfx_c_string(name), idx(i), idx(j), idx(k), v)
    value = status == TFX_OK .and. v /= 0
  end function tfx_keyword_logical_f

  ! The whole string, however long (the buffer grows until it fits).
  function tfx_keyword_string_f(ctx, name, value, i, j, k) result(status)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: name
    character(len=:), allocatable, intent(out) :: value
    integer, intent(in), optional :: i, j, k
    integer :: status
    character(kind=c_char, len=:), allocatable :: buffer
    integer :: n, nul
    n = 256
    do
      allocate (character(kind=c_char, len=n) :: buffer)
      status = tfx_keyword_string(ctx, tfx_c_string(name), idx(i), idx(j), idx(k), buffer, &
                                  int(n, c_size_t))
      if (status /= TFX_TRUNCATED .or. n >= 16 * 1024 * 1024) exit
      deallocate (buffer)
      n = 8 * n
    end do
    value = ""
    if (status /= TFX_OK .and. status /= TFX_TRUNCATED) return
    nul = index(buffer, c_null_char)
    if (nul == 0) nul = n + 1
    value = buffer(1:nul - 1)
  end function tfx_keyword_string_f

  ! level: TFX_LOG_ERROR, TFX_LOG_WARNING, TFX_LOG_STATUS, TFX_LOG_INFO.
  subroutine tfx_log_f(ctx, level, message)
    type(c_ptr), intent(in) :: ctx
    integer, intent(in) :: level
    character(len=*), intent(in) :: message
    call tfx_log(ctx, int(level, c_int), tfx_c_string(message))
  end subroutine tfx_log_f

  ! The hook's failure: return after calling this; the run then stops with exit code 1.
  subroutine tfx_fail_f(ctx, message)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: message
    call tfx_fail(ctx, tfx_c_string(message))
  end subroutine tfx_fail_f

  subroutine tfx_request_stop_f(ctx, reason)
    type(c_ptr), intent(in) :: ctx
    character(len=*), intent(in) :: reason
    call tfx_request_stop(ctx, tfx_c_string(reason))
  end subroutine tfx_request_stop_f

  ! An optional MFIX index, 1 when omitted.
  pure function idx(i) result(c)
    integer, intent(in), optional :: i
    integer(c_int) :: c
    c = 1
    if (present(i)) c = int(i, c_int)
  end function idx

end module tribofix_usr
