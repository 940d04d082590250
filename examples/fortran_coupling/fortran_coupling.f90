! A flight simulator's 60 Hz frame loop in Fortran 2003 over dustwake's C API (module dustwake,
! capi/dustwake.f90): the flight and the table of examples/c_coupling/c_coupling.c. The Bo105
! hovers at hub height 3R (R = 4.912 m) for 1 s, then flies straight down to 0.5R in 10 s
! (1.23 m/s) at constant collective, over a bed of 100 um dust.
!
!   fortran_coupling CASE.toml [SECONDS]
!
! CASE.toml is the installed share/dustwake/examples/landing_approach.toml (or another case);
! SECONDS (default 11, the whole flight) stops the same flight early. Every 30 frames (0.5 s)
! one row: the clock; the hub height over R and the thrust, both averaged over the row's
! frames; the gain thrust / T_OGE (T_OGE: the mean thrust from 0.5 s to 1.5 s into the
! descent, from 2.94R to 2.69R, out of ground effect at the same descent rate);
! Cheeseman-Bennett's 1/(1 - (R/4z)^2) (at constant power); the transmittance from the pilot's
! eye (1.0 m forward of and 1.0 m below the hub) straight ahead and 30 deg down; the dust
! lift-offs so far (counted by an event callback). Stops with exit status 1 and the library's
! message as soon as a call fails, or if the callback missed an event.
! The callback lives in a module because it must: an event callback is a module procedure (or
! an external one), never an internal one after the program's `contains`. The library keeps
! its address and calls it from every later step, and an internal procedure's address (a
! stack trampoline giving it its host's variables) is not valid then, nor portable
! (capi/dustwake.f90, dw_sim_set_event_callback).
module coupling_events
  use, intrinsic :: iso_c_binding
  use dustwake, only: DW_EVENT_ENTRAINMENT
  implicit none
contains
  ! dw_event_fn: adds the count to the integer(c_int64_t) that user_data points to.
  integer(c_int) function count_lift_offs(kind, count, time_s, user_data) bind(c)
    integer(c_int), value :: kind
    integer(c_int64_t), value :: count
    real(c_double), value :: time_s
    type(c_ptr), value :: user_data
    integer(c_int64_t), pointer :: total
    if (kind /= DW_EVENT_ENTRAINMENT .or. time_s < 0.0_c_double) then  ! never: registered so
      count_lift_offs = 1
      return
    end if
    call c_f_pointer(user_data, total)
    total = total + count
    count_lift_offs = 0  ! go on
  end function
end module coupling_events

program fortran_coupling
  use, intrinsic :: iso_c_binding
  use dustwake
  use coupling_events
  implicit none

  real(c_double), parameter :: frame_s = 1.0_c_double / 60.0_c_double
  real(c_double), parameter :: radius_m = 4.912_c_double  ! the case's rotor radius
  real(c_double), parameter :: hover_s = 1.0_c_double, descent_s = 10.0_c_double
  ! T_OGE: the mean thrust from reference_start_s to reference_end_s into the descent.
  real(c_double), parameter :: reference_start_s = 0.5_c_double, reference_end_s = 1.5_c_double
  integer, parameter :: row_frames = 30
  ! Straight ahead (+x) and 30 deg down: (cos 30, 0, -sin 30).
  real(c_double), parameter :: directions(3, 2) = reshape([1.0_c_double, 0.0_c_double, &
      0.0_c_double, 0.8660254037844386_c_double, 0.0_c_double, -0.5_c_double], [3, 2])
  character(len=4096) :: path, arg
  real(c_double) :: seconds, t0, t1, t, thrust, torque, power, ct, collective
  real(c_double) :: hub(3), hub_velocity(3), position(3), velocity(3), eye(3)
  real(c_double) :: transmittance(2)
  real(c_double) :: t_oge, sum_thrust, sum_z, sum_reference, mean_thrust, z_over_R
  logical :: have_reference
  integer(c_int64_t), target :: lifted
  integer(c_int64_t) :: lifted_counted
  integer :: frame, frames, in_row, reference_frames
  type(c_ptr) :: sim

  if (command_argument_count() < 1 .or. command_argument_count() > 2) then
    write (*, '(a)') 'usage: fortran_coupling CASE.toml [SECONDS]'
    stop 2
  end if
  call get_command_argument(1, path)
  seconds = hover_s + descent_s
  if (command_argument_count() == 2) then
    call get_command_argument(2, arg)
    read (arg, *) seconds
  end if
  lifted = 0
  t_oge = 0.0_c_double
  have_reference = .false.
  sum_reference = 0.0_c_double
  reference_frames = 0
  sum_thrust = 0.0_c_double
  sum_z = 0.0_c_double
  in_row = 0

  call check(dw_sim_create_from_file_f(path, sim), c_null_ptr, 'create')
  call check(dw_sim_set_event_callback(sim, DW_EVENT_ENTRAINMENT, &
                                       c_funloc(count_lift_offs), c_loc(lifted)), &
             sim, 'set_event_callback')
  call check(dw_sim_collective(sim, 0_c_size_t, collective), sim, 'collective')
  write (*, '(4a, f0.3, a)') 'dustwake ', dw_version_string_f(), ': ', trim(path) // &
      ', collective held at ', collective, ' deg'
  write (*, '(a6, a9, a10, a8, a8, a9, a9, a8)') 't_s', 'z_over_R', 'thrust_N', 'gain', &
      'CB_eq1', 'T_ahead', 'T_30down', 'lifted'

  frames = nint(seconds / frame_s)
  do frame = 0, frames - 1
    ! The aircraft's state at the start of the frame, its velocity held over the frame.
    t0 = frame * frame_s
    t1 = t0 + frame_s
    hub = [0.0_c_double, 0.0_c_double, planned_height(t0)]
    hub_velocity = [0.0_c_double, 0.0_c_double, (planned_height(t1) - planned_height(t0)) / frame_s]
    call check(dw_sim_set_hub_motion(sim, 0_c_size_t, hub, hub_velocity), sim, 'set_hub_motion')
    call check(dw_sim_step(sim, frame_s), sim, 'step')
    call check(dw_sim_rotor_loads(sim, 0_c_size_t, thrust, torque, power, ct), sim, 'rotor_loads')
    sum_thrust = sum_thrust + thrust
    sum_z = sum_z + 0.5_c_double * (hub(3) + planned_height(t1))
    in_row = in_row + 1
    if (t0 >= hover_s + reference_start_s - 1e-9_c_double .and. &
        t1 <= hover_s + reference_end_s + 1e-9_c_double) then
      sum_reference = sum_reference + thrust
      reference_frames = reference_frames + 1
      if (reference_frames == nint((reference_end_s - reference_start_s) / frame_s)) then
        t_oge = sum_reference / reference_frames
        have_reference = .true.
      end if
    end if
    if (in_row < row_frames .and. frame + 1 < frames) cycle

    mean_thrust = sum_thrust / in_row
    z_over_R = sum_z / in_row / radius_m
    call check(dw_sim_requested_time(sim, t), sim, 'requested_time')
    call check(dw_sim_hub_motion(sim, 0_c_size_t, position, velocity), sim, 'hub_motion')
    eye = position + [1.0_c_double, 0.0_c_double, -1.0_c_double]  ! the pilot's eye
    ! The optical depth is left out (an optional output: NULL in C); only T is printed.
    call check(dw_sim_line_of_sight(sim, eye, 2_c_size_t, directions, 100.0_c_double, &
                                    transmittance=transmittance), sim, 'line_of_sight')
    if (have_reference) then
      write (*, '(f6.2, f9.3, f10.1, 2f8.4, 2f9.4, i8)') t, z_over_R, mean_thrust, &
          mean_thrust / t_oge, cheeseman_bennett(z_over_R), transmittance, lifted
    else
      write (*, '(f6.2, f9.3, f10.1, a8, f8.4, 2f9.4, i8)') t, z_over_R, mean_thrust, '-', &
          cheeseman_bennett(z_over_R), transmittance, lifted
    end if
    in_row = 0
    sum_thrust = 0.0_c_double
    sum_z = 0.0_c_double
  end do
  if (have_reference) write (*, '(a, f0.1, a, f3.1, a, f3.1, a)') 'T_OGE = ', t_oge, &
      ' N: the mean thrust from ', reference_start_s, ' to ', reference_end_s, &
      ' s into the descent'

  call check(dw_sim_event_count(sim, DW_EVENT_ENTRAINMENT, lifted_counted), sim, &
             'event_count')
  call check(dw_sim_destroy(sim), c_null_ptr, 'destroy')
  if (lifted /= lifted_counted) then
    write (*, '(a, i0, a, i0)') 'fortran_coupling: the callback saw ', lifted, &
        ' lift-offs, the counter has ', lifted_counted
    stop 1
  end if

contains

  ! The hub height the flight plan puts at time t, m: hover at 3R, then a constant descent
  ! rate down to 0.5R.
  real(c_double) function planned_height(time_s)
    real(c_double), intent(in) :: time_s
    real(c_double), parameter :: top = 3.0_c_double * radius_m, bottom = 0.5_c_double * radius_m
    if (time_s <= hover_s) then
      planned_height = top
    else if (time_s >= hover_s + descent_s) then
      planned_height = bottom
    else
      planned_height = top + (bottom - top) * (time_s - hover_s) / descent_s
    end if
  end function

  ! Cheeseman & Bennett's ratio of thrust in to out of ground effect at constant power.
  real(c_double) function cheeseman_bennett(z_R)
    real(c_double), intent(in) :: z_R
    cheeseman_bennett = 1.0_c_double / (1.0_c_double - (1.0_c_double / (4.0_c_double * z_R))**2)
  end function

  ! Stops the program with the library's message when a call did not succeed.
  subroutine check(status, handle, what)
    integer(c_int), intent(in) :: status
    type(c_ptr), intent(in) :: handle
    character(len=*), intent(in) :: what
    integer(c_int) :: ignored
    if (status == DW_OK) return
    write (*, '(5a)') 'fortran_coupling: ', what, ': ', dw_last_error_f(handle), &
                      ' (' // dw_status_string_f(status) // ')'
    if (c_associated(handle)) ignored = dw_sim_destroy(handle)
    stop 1
  end subroutine

end program fortran_coupling
