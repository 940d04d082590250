! dustwake: the Fortran binding of dustwake's C API (capi/dustwake.h).
!
! One interface per C function, bound by name with iso_c_binding (no name-mangled symbols), so
! the meaning, units and statuses of every argument are those of dustwake.h. Compile this file
! with your own compiler and link libdustwake_c. It is Fortran 2003 but for one feature of
! Fortran 2018 (TS 29113): optional dummy arguments of bind(c) interfaces (gfortran:
! -std=f2018 or no -std; an older -std refuses them).
!   - the handle is a type(c_ptr); statuses are integer(c_int) and compare with the DW_*
!     parameters below; rotor indices are 0-based, as in C;
!   - points are real(c_double) arrays of 3*n values (x1, y1, z1, x2, ...): a (3, n) array
!     passes as it is;
!   - outputs that dustwake.h says may be NULL are optional arguments: leave one out (by
!     keyword for the later ones, e.g. dw_sim_line_of_sight(..., transmittance=t) or
!     dw_sim_hub_attitude(sim, 0_c_size_t, shaft_axis=axis)) and the library gets NULL;
!   - strings: the wrappers dw_sim_create_from_string_f and dw_sim_create_from_file_f take a
!     character(len=*) (its length is explicit; trailing blanks of a file name are dropped) and
!     dw_last_error_f returns the message as a character(len=:), allocatable;
!   - dw_sim_export_clusters keeps its type(c_ptr) arrays (any may be c_null_ptr: pass
!     c_loc(x) of a real(c_double), target array, or of an integer(c_int) array for state),
!     as callers already use it; dw_sim_export_clusters_f takes the arrays themselves as
!     optional arguments instead;
!   - event records: type(dw_event_record) below is dustwake.h's struct dw_event_record;
!     dw_sim_event_records' `first` counts from 0, as in C;
!   - callbacks: a bind(c) function matching dw_event_fn, passed with c_funloc. It must be a
!     module procedure (or an external one), never an internal one (after a program's or a
!     procedure's `contains`): the library keeps its address and calls it from later steps,
!     when an internal procedure's address (a trampoline on the stack, for access to its
!     host's variables) is no longer valid. See dw_sim_set_event_callback below and
!     examples/fortran_coupling.
module dustwake
  use, intrinsic :: iso_c_binding
  implicit none
  private :: c_string

  ! dw_status (dustwake.h: DW_STATUS_LIST)
  integer(c_int), parameter :: DW_OK = 0, DW_DISCARD = 1, DW_ERR_NULL = -1, &
                               DW_ERR_ARGUMENT = -2, DW_ERR_CASE = -3, DW_ERR_STATE = -4, &
                               DW_ERR_NUMERICAL = -5, DW_ERR_STOPPED_BY_CALLBACK = -6, &
                               DW_ERR_IO = -7, DW_ERR_MEMORY = -8, DW_ERR_INTERNAL = -9
  ! dw_cluster_state
  integer(c_int), parameter :: DW_CLUSTER_BED = 0, DW_CLUSTER_BOUNDARY_LAYER = 1, &
                               DW_CLUSTER_AIRBORNE = 2, DW_CLUSTER_DEPOSITED = 3
  ! dw_event_kind bits
  integer(c_int), parameter :: DW_EVENT_ENTRAINMENT = 1, DW_EVENT_DEPOSITION = 2, &
                               DW_EVENT_EXIT = 4, DW_EVENT_IMPACT = 8, DW_EVENT_REBOUND = 16, &
                               DW_EVENT_EJECTION = 32, DW_EVENT_MERGE = 64, DW_EVENT_ALL = 127
  ! dw_frame and dw_loads_average (dw_sim_rotor_hub_loads)
  integer(c_int), parameter :: DW_FRAME_WORLD = 0, DW_FRAME_HUB = 1, &
                               DW_LOADS_INSTANT = 0, DW_LOADS_REVOLUTION_MEAN = 1

  ! dw_event_record (dustwake.h, Event records): one event; ids that do not apply are -1
  type, bind(c) :: dw_event_record
    integer(c_int) :: kind                          ! one DW_EVENT_* bit
    integer(c_int64_t) :: cluster_id, other_id
    real(c_double) :: time_s                        ! s
    real(c_double) :: position_m(3), velocity_mps(3)  ! m, m/s
    real(c_double) :: weight, mass_kg               ! grains, kg
    real(c_double) :: ejected_grains, crater_volume_m3  ! N_B, m^3 (impacts)
  end type

  interface
    integer(c_int) function dw_version_number() bind(c, name="dw_version_number")
      import :: c_int
    end function

    type(c_ptr) function dw_version_string() bind(c, name="dw_version_string")
      import :: c_ptr
    end function

    type(c_ptr) function dw_status_string(status) bind(c, name="dw_status_string")
      import :: c_ptr, c_int
      integer(c_int), value :: status
    end function

    type(c_ptr) function dw_last_error(sim) bind(c, name="dw_last_error")
      import :: c_ptr
      type(c_ptr), value :: sim
    end function

    integer(c_int) function dw_sim_create_from_string(toml, sim) &
        bind(c, name="dw_sim_create_from_string")
      import :: c_int, c_ptr, c_char
      character(kind=c_char), dimension(*), intent(in) :: toml  ! NUL-terminated
      type(c_ptr), intent(out) :: sim
    end function

    integer(c_int) function dw_sim_create_from_file(path, sim) &
        bind(c, name="dw_sim_create_from_file")
      import :: c_int, c_ptr, c_char
      character(kind=c_char), dimension(*), intent(in) :: path  ! NUL-terminated
      type(c_ptr), intent(out) :: sim
    end function

    integer(c_int) function dw_sim_destroy(sim) bind(c, name="dw_sim_destroy")
      import :: c_int, c_ptr
      type(c_ptr), value :: sim
    end function

    integer(c_int) function dw_sim_step(sim, dt_s) bind(c, name="dw_sim_step")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), value :: dt_s
    end function

    integer(c_int) function dw_sim_advance_to(sim, t_s) bind(c, name="dw_sim_advance_to")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), value :: t_s
    end function

    integer(c_int) function dw_sim_time(sim, t_s) bind(c, name="dw_sim_time")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: t_s
    end function

    integer(c_int) function dw_sim_requested_time(sim, t_s) bind(c, name="dw_sim_requested_time")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: t_s
    end function

    integer(c_int) function dw_sim_internal_step(sim, dt_s) bind(c, name="dw_sim_internal_step")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: dt_s
    end function

    integer(c_int) function dw_sim_rotor_count(sim, count) bind(c, name="dw_sim_rotor_count")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), intent(out) :: count
    end function

    integer(c_int) function dw_sim_rotor_loads(sim, rotor, thrust_N, torque_Nm, power_W, CT) &
        bind(c, name="dw_sim_rotor_loads")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), intent(out) :: thrust_N, torque_Nm, power_W, CT
    end function

    integer(c_int) function dw_sim_rotor_hub_loads(sim, rotor, frame, average, force_N, &
                                                   moment_Nm) bind(c, name="dw_sim_rotor_hub_loads")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      integer(c_int), value :: frame, average  ! DW_FRAME_*, DW_LOADS_*
      real(c_double), dimension(3), intent(out) :: force_N, moment_Nm  ! N, N m
    end function

    integer(c_int) function dw_sim_set_cyclic(sim, rotor, cyclic_1c_deg, cyclic_1s_deg) &
        bind(c, name="dw_sim_set_cyclic")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), value :: cyclic_1c_deg, cyclic_1s_deg
    end function

    integer(c_int) function dw_sim_cyclic(sim, rotor, cyclic_1c_deg, cyclic_1s_deg) &
        bind(c, name="dw_sim_cyclic")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), intent(out) :: cyclic_1c_deg, cyclic_1s_deg
    end function

    integer(c_int) function dw_sim_set_collective(sim, rotor, collective_deg) &
        bind(c, name="dw_sim_set_collective")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), value :: collective_deg
    end function

    integer(c_int) function dw_sim_collective(sim, rotor, collective_deg) &
        bind(c, name="dw_sim_collective")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), intent(out) :: collective_deg
    end function

    integer(c_int) function dw_sim_set_hub_motion(sim, rotor, position_m, velocity_mps) &
        bind(c, name="dw_sim_set_hub_motion")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), dimension(3), intent(in) :: position_m, velocity_mps
    end function

    integer(c_int) function dw_sim_hub_motion(sim, rotor, position_m, velocity_mps) &
        bind(c, name="dw_sim_hub_motion")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), dimension(3), intent(out) :: position_m, velocity_mps
    end function

    integer(c_int) function dw_sim_set_rpm(sim, rotor, rpm) bind(c, name="dw_sim_set_rpm")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), value :: rpm
    end function

    integer(c_int) function dw_sim_rpm(sim, rotor, rpm) bind(c, name="dw_sim_rpm")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), intent(out) :: rpm
    end function

    ! Wind (dustwake.h)
    integer(c_int) function dw_sim_set_wind(sim, wind_mps) bind(c, name="dw_sim_set_wind")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), dimension(3), intent(in) :: wind_mps
    end function

    integer(c_int) function dw_sim_wind(sim, wind_mps) bind(c, name="dw_sim_wind")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), dimension(3), intent(out) :: wind_mps
    end function

    ! Frames with a time budget (dustwake.h). behind_s: pass a real(c_double) (it may not
    ! be omitted from Fortran; C's NULL is for C callers).
    integer(c_int) function dw_sim_step_budget(sim, dt_s, max_wall_s, behind_s) &
        bind(c, name="dw_sim_step_budget")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), value :: dt_s, max_wall_s
      real(c_double), intent(out) :: behind_s
    end function

    integer(c_int) function dw_sim_behind(sim, behind_s) bind(c, name="dw_sim_behind")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: behind_s
    end function

    ! Queries for a host (dustwake.h). dw_sim_export_moving_clusters takes type(c_ptr) arrays
    ! as dw_sim_export_clusters does.
    integer(c_int) function dw_sim_rotor_geometry(sim, rotor, radius_m, blades, chord_m, hub_m, &
                                                  rpm, collective_deg) &
        bind(c, name="dw_sim_rotor_geometry")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), intent(out) :: radius_m, chord_m, rpm, collective_deg
      integer(c_int), intent(out) :: blades
      real(c_double), dimension(3), intent(out) :: hub_m
    end function

    integer(c_int) function dw_sim_moving_cluster_count(sim, count) &
        bind(c, name="dw_sim_moving_cluster_count")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), intent(out) :: count
    end function

    integer(c_int) function dw_sim_export_moving_clusters(sim, capacity, x, y, z, u, v, w, &
                                                          diameter, weight, state) &
        bind(c, name="dw_sim_export_moving_clusters")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: x, y, z, u, v, w, diameter, weight, state
    end function

    integer(c_int) function dw_sim_loads_time(sim, t_s) bind(c, name="dw_sim_loads_time")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: t_s
    end function

    integer(c_int) function dw_sim_velocity(sim, n, xyz, uvw) bind(c, name="dw_sim_velocity")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: n
      real(c_double), dimension(*), intent(in) :: xyz   ! 3*n, m
      real(c_double), dimension(*), intent(out) :: uvw  ! 3*n, m/s
    end function

    integer(c_int) function dw_sim_cluster_count(sim, count) bind(c, name="dw_sim_cluster_count")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), intent(out) :: count
    end function

    integer(c_int) function dw_sim_export_clusters(sim, capacity, x, y, z, u, v, w, diameter, &
                                                   weight, state) &
        bind(c, name="dw_sim_export_clusters")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), value :: capacity
      type(c_ptr), value :: x, y, z, u, v, w, diameter, weight, state
    end function

    integer(c_int) function dw_sim_ledger(sim, initial_kg, resting_kg, mobilised_kg, exited_kg) &
        bind(c, name="dw_sim_ledger")
      import :: c_int, c_ptr, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(out) :: initial_kg, resting_kg, mobilised_kg, exited_kg
    end function

    integer(c_int) function dw_sim_line_of_sight(sim, eye_m, n, directions, range_m, &
                                                 optical_depth, transmittance) &
        bind(c, name="dw_sim_line_of_sight")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      real(c_double), intent(in) :: eye_m(3)
      integer(c_size_t), value :: n
      real(c_double), intent(in) :: directions(3, *)
      real(c_double), value :: range_m
      real(c_double), intent(out), optional :: optical_depth(*), transmittance(*)  ! n each
    end function

    integer(c_int) function dw_sim_event_count(sim, kind, count) &
        bind(c, name="dw_sim_event_count")
      import :: c_int, c_ptr, c_int64_t
      type(c_ptr), value :: sim
      integer(c_int), value :: kind
      integer(c_int64_t), intent(out) :: count
    end function

    integer(c_int) function dw_sim_event_counts(sim, entrainments, depositions, exits) &
        bind(c, name="dw_sim_event_counts")
      import :: c_int, c_ptr, c_int64_t
      type(c_ptr), value :: sim
      integer(c_int64_t), intent(out) :: entrainments, depositions, exits
    end function

    integer(c_int) function dw_sim_dust_concentration(sim, radius_m, n, xyz, concentration) &
        bind(c, name="dw_sim_dust_concentration")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      real(c_double), value :: radius_m
      integer(c_size_t), value :: n
      real(c_double), dimension(*), intent(in) :: xyz             ! 3*n, m
      real(c_double), dimension(*), intent(out) :: concentration  ! n, kg/m^3
    end function

    ! fn: c_funloc of a function
    !   integer(c_int) function f(kind, count, time_s, user_data) bind(c)
    !     integer(c_int), value :: kind; integer(c_int64_t), value :: count
    !     real(c_double), value :: time_s; type(c_ptr), value :: user_data
    ! or c_null_funptr to remove the callback. f must be a module procedure (as in
    ! examples/fortran_coupling) or an external one, not an internal procedure (one after a
    ! program's or procedure's `contains`): the library keeps its address and calls it from
    ! later steps, and an internal procedure's address (a trampoline on the stack, for host
    ! association) is not valid once its host has returned, nor portable.
    integer(c_int) function dw_sim_set_event_callback(sim, mask, fn, user_data) &
        bind(c, name="dw_sim_set_event_callback")
      import :: c_int, c_ptr, c_funptr
      type(c_ptr), value :: sim
      integer(c_int), value :: mask  ! unsigned in C; the bits are < 8
      type(c_funptr), value :: fn
      type(c_ptr), value :: user_data
    end function

    integer(c_int) function dw_sim_set_hub_attitude(sim, rotor, roll_pitch_yaw_deg, &
        angular_velocity_rad_s) bind(c, name="dw_sim_set_hub_attitude")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), dimension(3), intent(in) :: roll_pitch_yaw_deg, angular_velocity_rad_s
    end function

    integer(c_int) function dw_sim_hub_attitude(sim, rotor, roll_pitch_yaw_deg, &
        angular_velocity_rad_s, shaft_axis) bind(c, name="dw_sim_hub_attitude")
      import :: c_int, c_ptr, c_size_t, c_double
      type(c_ptr), value :: sim
      integer(c_size_t), value :: rotor
      real(c_double), dimension(3), intent(out), optional :: roll_pitch_yaw_deg, &
                                                             angular_velocity_rad_s, shaft_axis
    end function

    ! State: checkpoints and roll-back (dustwake.h). buffer: c_loc of an integer(c_int8_t)
    ! (or any) target array of at least size bytes.
    integer(c_int) function dw_sim_state_size(sim, size) bind(c, name="dw_sim_state_size")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), intent(out) :: size
    end function

    integer(c_int) function dw_sim_get_state(sim, buffer, capacity, size) &
        bind(c, name="dw_sim_get_state")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim, buffer
      integer(c_size_t), value :: capacity
      integer(c_size_t), intent(out) :: size
    end function

    integer(c_int) function dw_sim_set_state(sim, buffer, size) bind(c, name="dw_sim_set_state")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim, buffer
      integer(c_size_t), value :: size
    end function

    integer(c_int) function dw_sim_save_checkpoint(sim, path) &
        bind(c, name="dw_sim_save_checkpoint")
      import :: c_int, c_ptr, c_char
      type(c_ptr), value :: sim
      character(kind=c_char), dimension(*), intent(in) :: path  ! NUL-terminated
    end function

    integer(c_int) function dw_sim_create_from_checkpoint(path, sim) &
        bind(c, name="dw_sim_create_from_checkpoint")
      import :: c_int, c_ptr, c_char
      character(kind=c_char), dimension(*), intent(in) :: path  ! NUL-terminated
      type(c_ptr), intent(out) :: sim
    end function

    ! Event records (dustwake.h): the last internal step's events, one record each.
    integer(c_int) function dw_sim_set_event_records(sim, mask) &
        bind(c, name="dw_sim_set_event_records")
      import :: c_int, c_ptr
      type(c_ptr), value :: sim
      integer(c_int), value :: mask  ! unsigned in C; the bits are < 8
    end function

    integer(c_int) function dw_sim_event_record_count(sim, count) &
        bind(c, name="dw_sim_event_record_count")
      import :: c_int, c_ptr, c_size_t
      type(c_ptr), value :: sim
      integer(c_size_t), intent(out) :: count
    end function

    ! Copies records first .. first + written - 1 (from 0) into out(1 .. written).
    integer(c_int) function dw_sim_event_records(sim, first, capacity, out, written) &
        bind(c, name="dw_sim_event_records")
      import :: c_int, c_ptr, c_size_t, dw_event_record
      type(c_ptr), value :: sim
      integer(c_size_t), value :: first, capacity
      type(dw_event_record), intent(out), optional :: out(*)  ! capacity; absent if 0
      integer(c_size_t), intent(out) :: written
    end function
  end interface

contains

  ! A NUL-terminated C string's text as a Fortran string ("" for a null pointer).
  function c_string(p) result(s)
    type(c_ptr), intent(in) :: p
    character(len=:), allocatable :: s
    character(kind=c_char), dimension(:), pointer :: chars
    integer :: n
    interface
      integer(c_size_t) function strlen(str) bind(c, name="strlen")
        import :: c_ptr, c_size_t
        type(c_ptr), value :: str
      end function
    end interface
    if (.not. c_associated(p)) then
      s = ""
      return
    end if
    n = int(strlen(p))
    call c_f_pointer(p, chars, [n])
    allocate(character(len=n) :: s)
    s = transfer(chars(1:n), s)
  end function

  !> dw_sim_create_from_string with a Fortran string (its whole length is the case text).
  integer(c_int) function dw_sim_create_from_string_f(toml, sim) result(status)
    character(len=*), intent(in) :: toml
    type(c_ptr), intent(out) :: sim
    status = dw_sim_create_from_string(toml // c_null_char, sim)
  end function

  !> dw_sim_create_from_file with a Fortran string (trailing blanks dropped).
  integer(c_int) function dw_sim_create_from_file_f(path, sim) result(status)
    character(len=*), intent(in) :: path
    type(c_ptr), intent(out) :: sim
    status = dw_sim_create_from_file(trim(path) // c_null_char, sim)
  end function

  !> dw_sim_save_checkpoint with a Fortran string (trailing blanks dropped).
  integer(c_int) function dw_sim_save_checkpoint_f(sim, path) result(status)
    type(c_ptr), intent(in) :: sim
    character(len=*), intent(in) :: path
    status = dw_sim_save_checkpoint(sim, trim(path) // c_null_char)
  end function

  !> dw_sim_create_from_checkpoint with a Fortran string (trailing blanks dropped).
  integer(c_int) function dw_sim_create_from_checkpoint_f(path, sim) result(status)
    character(len=*), intent(in) :: path
    type(c_ptr), intent(out) :: sim
    status = dw_sim_create_from_checkpoint(trim(path) // c_null_char, sim)
  end function

  !> dw_sim_export_clusters with the arrays themselves, each optional (left out: not copied).
  !> Each given array has at least capacity elements.
  integer(c_int) function dw_sim_export_clusters_f(sim, capacity, x, y, z, u, v, w, diameter, &
                                                   weight, state) result(status)
    type(c_ptr), intent(in) :: sim
    integer(c_size_t), intent(in) :: capacity
    real(c_double), dimension(capacity), intent(inout), optional, target :: x, y, z, u, v, w, &
                                                                           diameter, weight
    integer(c_int), dimension(capacity), intent(inout), optional, target :: state
    type(c_ptr) :: p(9)
    p = c_null_ptr
    if (capacity > 0) then
      if (present(x)) p(1) = c_loc(x)
      if (present(y)) p(2) = c_loc(y)
      if (present(z)) p(3) = c_loc(z)
      if (present(u)) p(4) = c_loc(u)
      if (present(v)) p(5) = c_loc(v)
      if (present(w)) p(6) = c_loc(w)
      if (present(diameter)) p(7) = c_loc(diameter)
      if (present(weight)) p(8) = c_loc(weight)
      if (present(state)) p(9) = c_loc(state)
    end if
    status = dw_sim_export_clusters(sim, capacity, p(1), p(2), p(3), p(4), p(5), p(6), p(7), &
                                    p(8), p(9))
  end function

  !> dw_last_error as a Fortran string (sim may be c_null_ptr: the thread's last message).
  function dw_last_error_f(sim) result(message)
    type(c_ptr), intent(in) :: sim
    character(len=:), allocatable :: message
    message = c_string(dw_last_error(sim))
  end function

  !> dw_status_string as a Fortran string.
  function dw_status_string_f(status) result(message)
    integer(c_int), intent(in) :: status
    character(len=:), allocatable :: message
    message = c_string(dw_status_string(status))
  end function

  !> dw_version_string as a Fortran string.
  function dw_version_string_f() result(version)
    character(len=:), allocatable :: version
    version = c_string(dw_version_string())
  end function

end module dustwake
