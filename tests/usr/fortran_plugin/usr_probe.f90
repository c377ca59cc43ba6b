! Test plugin (tests/usr/test_usr.cpp): the Fortran twin of tests/usr/cpp_plugin/usr_probe.cpp.
! It writes the same lines to probe.txt through the tribofix_usr module's wrappers.
module probe_io
  use tribofix_usr
  implicit none
contains
  function probe_path(ctx) result(p)
    type(c_ptr), intent(in) :: ctx
    character(len=:), allocatable :: p
    p = tfx_run_dir_f(ctx) // "/probe.txt"
  end function probe_path
end module probe_io

subroutine probe_usr0(ctx) bind(C, name="tfx_usr0")
  use tribofix_usr
  use probe_io
  implicit none
  type(c_ptr), value :: ctx
  real(c_double) :: c1, kw, c2, c501
  integer :: s1, sk, s2, s501, sn, sc, sl, u, nlog
  logical :: call_usr
  character(len=:), allocatable :: name
  c1 = tfx_usr_c_value(ctx, 1, s1)
  sk = tfx_get_keyword(ctx, "usr_c", kw, 1)
  c2 = tfx_usr_c_value(ctx, 2, s2)
  c501 = tfx_usr_c_value(ctx, 501, s501)
  sn = tfx_get_keyword(ctx, "USR_C_NAME", name, 1)
  sc = tfx_get_keyword(ctx, "CALL_USR", call_usr)
  sl = tfx_get_keyword(ctx, "NLOG", nlog)
  open (newunit=u, file=probe_path(ctx), status="replace", action="write")
  write (u, '(a,1x,g0,1x,g0,4(1x,i0))') "usr0", c1, kw, s1, sk, s2, s501
  write (u, '(a,1x,i0)') "abi", TFX_ABI_VERSION
  write (u, '(a,1x,a)') "run", tfx_run_name_f(ctx)
  write (u, '(a,1x,a,1x,i0)') "name", name, sn
  write (u, '(a,4(1x,i0))') "keys", merge(1, 0, call_usr), nlog, sc, sl
  close (u)
end subroutine probe_usr0

subroutine probe_usr1(ctx) bind(C, name="tfx_usr1")
  use tribofix_usr
  use probe_io
  use probe_state
  implicit none
  type(c_ptr), value :: ctx
  integer :: u
  usr1_calls = usr1_calls + 1
  open (newunit=u, file=probe_path(ctx), status="old", position="append", action="write")
  write (u, '(a,2(1x,i0),2(1x,g0))') "usr1", usr1_calls, tfx_nstep(ctx), tfx_time(ctx), tfx_dt(ctx)
  close (u)
end subroutine probe_usr1

subroutine probe_usr3(ctx) bind(C, name="tfx_usr3")
  use tribofix_usr
  use probe_io
  use probe_state
  implicit none
  type(c_ptr), value :: ctx
  integer :: u
  open (newunit=u, file=probe_path(ctx), status="old", position="append", action="write")
  write (u, '(a,2(1x,i0),1x,g0)') "usr3", usr1_calls, tfx_nstep(ctx), tfx_time(ctx)
  close (u)
end subroutine probe_usr3
