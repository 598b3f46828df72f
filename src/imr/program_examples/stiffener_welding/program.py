# Program for the stiffener welding cell: function calls P_C, wrapper functions P_W and
# execution functions P_E. The loading robot has no camera and photographs the pallet
# with the camera mounted over it; the welding robot carries a handheld camera. Each rib
# is joined onto the base plate (the scene's assemble_onto), so the loading robot lays
# the base plate on the welding table before the ribs.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Photograph machine 1 with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the part, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the magnetic gripper.
    control_device(robot, "magnetic_gripper", "on", machine_1)
    # Move to the place point of machine 2 and release the magnetic gripper.
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "magnetic_gripper", "off", machine_2)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def weld_1(workpiece_name, machine_1, robot):
    # Move to the photo point of the welding table and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the weld seam between the rib and the base plate and move to its start.
    seam = detect_weld_seam(image, workpiece_name)
    seam_path = motion_plan(robot, seam)
    move_by_path(robot, seam_path)
    # Weld along the seam with the welding gun.
    control_device(robot, "welding_gun", "on", machine_1)
    weld_along_seam(robot, seam)
    control_device(robot, "welding_gun", "off", machine_1)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    weld_1(workpiece, machine_1, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    weld_1(workpiece, machine_1, robot)


operation1("Transport", "P1", "Plate pallet", "Welding table 1", "Loading robot")
operation2("Transport", "S1", "Plate pallet", "Welding table 1", "Loading robot")
operation3("Weld", "S1", "Welding table 1", None, "Welding robot")
operation4("Transport", "S2", "Plate pallet", "Welding table 1", "Loading robot")
operation5("Weld", "S2", "Welding table 1", None, "Welding robot")
