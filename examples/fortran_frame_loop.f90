! A flight simulator's frame loop in Fortran over dustwake's C API (module dustwake,
! capi/dustwake.f90): step the rotor at 60 Hz and read the thrust each frame; an event callback
! counts the dust events (lift-offs, depositions, exits).
!
!   fortran_frame_loop CASE.toml [SECONDS]      (SECONDS defaults to 0.5)
!
! Prints one table row per frame; stops with exit status 1 and the library's message as soon
! as a call fails, or if the callback did not see every event the counters hold.
module frame_loop_events
  use, intrinsic :: iso_c_binding
  implicit none
contains
  ! dw_event_fn: adds the count to the integer(c_int64_t) that user_data points to.
  integer(c_int) function count_events(kind, count, time_s, user_data) bind(c)
    integer(c_int), value :: kind
    integer(c_int64_t), value :: count
    real(c_double), value :: time_s
    type(c_ptr), value :: user_data
    integer(c_int64_t), pointer :: total
    if (kind < 0 .or. time_s < 0.0_c_double) then  ! never: both are always >= 0
      count_events = 1
      return
    end if
    call c_f_pointer(user_data, total)
    total = total + count
    count_events = 0  ! go on
  end function
end module frame_loop_events

program fortran_frame_loop
  use, intrinsic :: iso_c_binding
  use dustwake
  use frame_loop_events
  implicit none

  real(c_double), parameter :: frame_s = 1.0_c_double / 60.0_c_double
  character(len=4096) :: path, arg
  real(c_double) :: seconds, t, thrust, torque, power, ct, hub(3), hub_velocity(3)
  real(c_double) :: below(3), uvw(3)
  integer(c_size_t) :: clusters
  integer(c_int64_t), target :: events = 0
  integer(c_int64_t) :: entrainments, depositions, exits
  integer :: frame, frames
  type(c_ptr) :: sim

  if (command_argument_count() < 1) then
    write (*, '(a)') 'usage: fortran_frame_loop CASE.toml [SECONDS]'
    stop 2
  end if
  call get_command_argument(1, path)
  seconds = 0.5_c_double
  if (command_argument_count() >= 2) then
    call get_command_argument(2, arg)
    read (arg, *) seconds
  end if

  call check(dw_sim_create_from_file_f(path, sim), c_null_ptr, 'create')
  call check(dw_sim_hub_motion(sim, 0_c_size_t, hub, hub_velocity), sim, 'hub_motion')
  call check(dw_sim_set_event_callback(sim, &
                                       ior(ior(DW_EVENT_ENTRAINMENT, DW_EVENT_DEPOSITION), DW_EVENT_EXIT), &
                                       c_funloc(count_events), c_loc(events)), sim, 'set_event_callback')
  write (*, '(a, a, a, f8.4, a)') 'dustwake ', dw_version_string_f(), ', hub at z = ', hub(3), ' m'
  write (*, '(a6, a9, a12, a10, a12, a10, a10)') 'frame', 't_s', 'thrust_N', 'CT', 'w_mid_mps', &
                                                'clusters', 'events'

  ! Half-way between the hub and the ground, under the blades at 3/4 of the 4.912 m radius.
  below = [hub(1) + 0.75_c_double * 4.912_c_double, hub(2), 0.5_c_double * hub(3)]
  frames = nint(seconds / frame_s)
  do frame = 1, frames
    call check(dw_sim_step(sim, frame_s), sim, 'step')
    call check(dw_sim_requested_time(sim, t), sim, 'requested_time')
    call check(dw_sim_rotor_loads(sim, 0_c_size_t, thrust, torque, power, ct), sim, 'rotor_loads')
    call check(dw_sim_velocity(sim, 1_c_size_t, below, uvw), sim, 'velocity')
    call check(dw_sim_cluster_count(sim, clusters), sim, 'cluster_count')
    write (*, '(i6, f9.4, f12.1, f10.6, f12.3, i10, i10)') frame, t, thrust, ct, uvw(3), clusters, &
                                                       events
  end do
  call check(dw_sim_event_counts(sim, entrainments, depositions, exits), sim, 'event_counts')
  write (*, '(a, i0, a, i0, a, i0, a, i0)') 'events: ', entrainments, ' lift-offs, ', &
      depositions, ' depositions, ', exits, ' exits; the callback saw ', events
  call check(dw_sim_destroy(sim), c_null_ptr, 'destroy')
  if (events /= entrainments + depositions + exits) stop 1

contains

  ! Stops the program with the library's message when a call did not succeed.
  subroutine check(status, handle, what)
    integer(c_int), intent(in) :: status
    type(c_ptr), intent(in) :: handle
    character(len=*), intent(in) :: what
    integer(c_int) :: ignored
    if (status == DW_OK) return
    write (*, '(5a)') 'fortran_frame_loop: ', what, ': ', dw_last_error_f(handle), &
                      ' (' // dw_status_string_f(status) // ')'
    if (c_associated(handle)) ignored = dw_sim_destroy(handle)
    stop 1
  end subroutine

end program fortran_frame_loop
