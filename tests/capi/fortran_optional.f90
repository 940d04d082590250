! The Fortran module's optional outputs and event records (capi/dustwake.f90), run by CTest as
! capi_fortran_optional: absent optional arguments reach the C API as NULL, and
! type(dw_event_record) reads the records as the C struct lays them out. Prints one line per
! check and stops with exit status 1 at the first that fails.
program fortran_optional
  use, intrinsic :: iso_c_binding
  use dustwake
  implicit none

  character(len=*), parameter :: nl = new_line('a')
  ! tests/test_capi_events.cpp's particle-mode case: grains lift, hop, impact and eject.
  character(len=*), parameter :: dust_case = '[air]' // nl // &
      'wind_mps = [20.0, 0.0, -1.0]' // nl // '[dust]' // nl // 'diameter_um = 100' // nl // &
      'domain_half_width_m = 50.0' // nl // '[dust.bed]' // nl // 'size_m = 4.0' // nl // &
      'particles = 500' // nl // '[dust.bombardment]' // nl // 'mode = "particle"' // nl
  character(len=*), parameter :: rotor_case = '[[rotor]]' // nl // 'blades = 4' // nl // &
      'radius_m = 4.912' // nl // 'chord_m = 0.27' // nl // 'root_cutout = 0.22' // nl // &
      'twist_deg = -6.2' // nl // 'rpm = 424.0' // nl // &
      'hub_m = [0.0, 0.0, 4.912]' // nl // 'collective_deg = 7.0' // nl // 'stations = 10' // &
      nl // '[wake]' // nl // 'azimuth_step_deg = 30.0' // nl // 'turns = 1.0' // nl
  type(c_ptr) :: sim
  type(dw_event_record), allocatable :: records(:)
  real(c_double) :: axis(3), rates(3), t, dt, eye(3), directions(3, 2), transmittance(2)
  real(c_double), allocatable :: z(:)
  integer(c_int), allocatable :: state(:)
  integer(c_size_t) :: n, written, clusters
  integer :: k, bad

  ! Absent outputs of dw_sim_hub_attitude: only the shaft axis, then only the rates.
  call check(dw_sim_create_from_string_f(rotor_case, sim), c_null_ptr, 'create (rotor)')
  axis = -1.0_c_double
  call check(dw_sim_hub_attitude(sim, 0_c_size_t, shaft_axis=axis), sim, 'hub_attitude')
  call expect(all(abs(axis - [0.0_c_double, 0.0_c_double, 1.0_c_double]) < 1e-12_c_double), &
              'hub_attitude with only shaft_axis: a level hub''s axis is +z')
  rates = -1.0_c_double
  call check(dw_sim_hub_attitude(sim, 0_c_size_t, angular_velocity_rad_s=rates), sim, &
             'hub_attitude')
  call expect(all(abs(rates) < 1e-12_c_double), 'hub_attitude with only the rates: at rest')
  call check(dw_sim_destroy(sim), c_null_ptr, 'destroy')

  call check(dw_sim_create_from_string_f(dust_case, sim), c_null_ptr, 'create (dust)')
  call check(dw_sim_set_event_records(sim, DW_EVENT_ALL), sim, 'set_event_records')
  call check(dw_sim_step(sim, 2.0_c_double / 60.0_c_double), sim, 'step')
  call check(dw_sim_time(sim, t), sim, 'time')
  call check(dw_sim_internal_step(sim, dt), sim, 'internal_step')

  ! Event records: count, then all of them; an absent `out` with capacity 0 writes none.
  call check(dw_sim_event_record_count(sim, n), sim, 'event_record_count')
  call expect(n > 0, 'the last internal step made records')
  written = 99
  call check(dw_sim_event_records(sim, 0_c_size_t, 0_c_size_t, written=written), sim, &
             'event_records (no out)')
  call expect(written == 0, 'event_records with out absent and capacity 0 writes none')
  allocate(records(n))
  call check(dw_sim_event_records(sim, 0_c_size_t, n, records, written), sim, 'event_records')
  call expect(written == n, 'event_records copies them all')
  bad = 0
  do k = 1, int(n)
    if (popcnt(records(k)%kind) /= 1 .or. records(k)%kind > DW_EVENT_ALL) bad = bad + 1
    if (records(k)%time_s < t - dt - 1e-12_c_double .or. records(k)%time_s > t + 1e-12_c_double) &
      bad = bad + 1
    if (records(k)%kind /= DW_EVENT_MERGE .and. records(k)%cluster_id < 0) bad = bad + 1
    if (records(k)%kind /= DW_EVENT_EJECTION .and. records(k)%kind /= DW_EVENT_MERGE .and. &
        records(k)%other_id /= -1) bad = bad + 1
    if (records(k)%kind /= DW_EVENT_MERGE .and. .not. (records(k)%mass_kg > 0.0_c_double)) &
      bad = bad + 1
  end do
  call expect(bad == 0, 'every record is one kind, inside the last step, with its ids and mass')

  ! dw_sim_export_clusters_f with only z and state; dw_sim_line_of_sight with only T.
  call check(dw_sim_cluster_count(sim, clusters), sim, 'cluster_count')
  allocate(z(clusters), state(clusters))
  z = -1.0_c_double
  state = -1
  call check(dw_sim_export_clusters_f(sim, clusters, z=z, state=state), sim, 'export_clusters_f')
  call expect(all(z >= 0.0_c_double) .and. all(state >= DW_CLUSTER_BED) .and. &
              all(state <= DW_CLUSTER_DEPOSITED), 'export_clusters_f fills the arrays given')
  eye = [-5.0_c_double, 0.0_c_double, 0.1_c_double]
  directions = reshape([1.0_c_double, 0.0_c_double, 0.0_c_double, &
                        0.0_c_double, 0.0_c_double, 1.0_c_double], [3, 2])
  transmittance = -1.0_c_double
  call check(dw_sim_line_of_sight(sim, eye, 2_c_size_t, directions, 100.0_c_double, &
                                  transmittance=transmittance), sim, 'line_of_sight')
  call expect(all(transmittance > 0.0_c_double .and. transmittance <= 1.0_c_double), &
              'line_of_sight with only the transmittance')
  call check(dw_sim_destroy(sim), c_null_ptr, 'destroy')
  write (*, '(a, i0, a)') 'fortran_optional: all checks passed (', n, ' records)'

contains

  subroutine check(status, handle, what)
    integer(c_int), intent(in) :: status
    type(c_ptr), intent(in) :: handle
    character(len=*), intent(in) :: what
    integer(c_int) :: ignored
    if (status == DW_OK) return
    write (*, '(5a)') 'fortran_optional: ', what, ': ', dw_last_error_f(handle), &
                      ' (' // dw_status_string_f(status) // ')'
    if (c_associated(handle)) ignored = dw_sim_destroy(handle)
    stop 1
  end subroutine

  subroutine expect(ok, what)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: what
    if (ok) then
      write (*, '(2a)') 'ok: ', what
    else
      write (*, '(2a)') 'FAILED: ', what
      stop 1
    end if
  end subroutine

end program fortran_optional
