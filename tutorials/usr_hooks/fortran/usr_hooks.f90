! Tutorial usr_hooks, Fortran variant (../README.md): the same hooks as ../usr_hooks.cpp.
!   usr0  reads the amplitude A = USR_C(1) and opens usr_trace.csv
!   usr1  at the start of every fluid step advances x over that step, dx/dt = A cos(t)
!   usr3  compares x at the end with the exact A (sin(t) - sin(t0)) and logs the error
! The hooks are module procedures with bind(C, name="tfx_usrN"): the C name is what the solver
! looks for; the state they share lives in the module.
module usr_hooks
  use tribofix_usr
  implicit none
  private

  real(c_double), save :: amplitude = 0, t0 = 0, x = 0
  integer, save :: csv = -1

contains

  pure function rate(t) result(f)
    real(c_double), intent(in) :: t
    real(c_double) :: f
    f = amplitude * cos(t)
  end function rate

  subroutine usr0(ctx) bind(C, name="tfx_usr0")
    type(c_ptr), value :: ctx
    character(len=:), allocatable :: path
    character(len=256) :: line
    integer :: status, ios
    amplitude = tfx_usr_c_value(ctx, 1, status)
    if (status /= TFX_OK) then
      call tfx_fail_f(ctx, "usr_hooks: set USR_C(1), the amplitude, in mfix.dat")  ! never STOP
      return
    end if
    t0 = tfx_time(ctx)
    x = 0
    path = tfx_run_dir_f(ctx) // "/usr_trace.csv"
    open (newunit=csv, file=path, status="replace", action="write", iostat=ios)
    if (ios /= 0) then
      call tfx_fail_f(ctx, "usr_hooks: cannot write " // path)
      return
    end if
    write (csv, '(a)') "time,x"
    write (csv, '(g0,",",g0)') t0, x
    write (line, '(a,g0,a)') "usr0: amplitude USR_C(1) = ", amplitude, ", trace in " // path
    call tfx_log_f(ctx, TFX_LOG_STATUS, line)
  end subroutine usr0

  subroutine usr1(ctx) bind(C, name="tfx_usr1")
    type(c_ptr), value :: ctx
    real(c_double) :: t, dt
    ! usr1 runs at the START of a step: tfx_time is the step's begin, tfx_dt its length.
    t = tfx_time(ctx)
    dt = tfx_dt(ctx)
    ! Classical RK4 on a right-hand side that depends on t only (= Simpson's rule): 4th order.
    x = x + dt / 6 * (rate(t) + 4 * rate(t + dt / 2) + rate(t + dt))
    write (csv, '(g0,",",g0)') t + dt, x
    flush (csv)  ! complete even if the run is stopped early
  end subroutine usr1

  subroutine usr3(ctx) bind(C, name="tfx_usr3")
    type(c_ptr), value :: ctx
    real(c_double) :: t, exact, error
    character(len=200) :: line
    if (csv /= -1) close (csv)
    csv = -1
    t = tfx_time(ctx)
    exact = amplitude * (sin(t) - sin(t0))
    error = abs(x - exact)
    write (line, '(a,f8.6,a,es19.12,a,es19.12,a,es9.2)') "usr3: x(", t, ") = ", x, &
      ", analytic USR_C(1) sin(t) = ", exact, ", error ", error
    call tfx_log_f(ctx, TFX_LOG_STATUS, line)
    if (error > 1d-6) call tfx_fail_f(ctx, "usr_hooks: the integration error is larger than expected")
  end subroutine usr3

end module usr_hooks
