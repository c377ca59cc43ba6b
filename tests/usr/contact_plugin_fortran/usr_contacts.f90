! Test plugin (tests/usr/test_usr.cpp): the Fortran twin of tests/usr/contact_plugin/usr_contacts.cpp,
! reading the events through the bind(C) type tfx_contact_event of the tribofix_usr module.
subroutine usr_contacts(ctx, events, count) bind(C, name="tfx_usr_contact_des")
  use tribofix_usr
  implicit none
  type(c_ptr), value :: ctx
  type(tfx_contact_event), intent(in) :: events(*)
  integer(c_size_t), value :: count
  integer :: u
  integer(c_size_t) :: e
  open (newunit=u, file=tfx_run_dir_f(ctx) // "/contacts.txt", position="append", action="write")
  do e = 1, count
    write (u, '(i0,1x,i0,1x,i0,1x,i0,3(1x,es24.16))') events(e)%kind, events(e)%wall, events(e)%i_id, &
      events(e)%j_id, events(e)%overlap, events(e)%max_overlap, events(e)%previous_max_overlap
  end do
  close (u)
end subroutine usr_contacts
