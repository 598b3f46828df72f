# Program for the pump casting polishing line: function calls P_C, wrapper functions P_W
# and execution functions P_E. The loader has no camera and photographs the infeed
# conveyor with the camera mounted over it; the polisher and the unloader carry handheld
# cameras. Both grippers are vacuum grippers (the castings are aluminium).


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Photograph machine 1 with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the casting, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the vacuum gripper.
    control_device(robot, "vacuum_gripper", "on", machine_1)
    # Move to the place point of machine 2 and release the vacuum gripper.
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "vacuum_gripper", "off", machine_2)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def polish_1(workpiece_name, machine_1, robot):
    # Move to the photo point of the polishing cell and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the casting's boundary, convert it to a polishing trajectory and move to its start.
    boundary = detect_boundary(image, workpiece_name)
    trajectory = compute_trajectory(robot, boundary)
    start_path = motion_plan(robot, trajectory)
    move_by_path(robot, start_path)
    # Polish along the trajectory with the polishing tool.
    control_device(robot, "polishing_tool", "on", machine_1)
    polish_along(robot, trajectory)
    control_device(robot, "polishing_tool", "off", machine_1)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def transport_2(workpiece_name, machine_1, machine_2, robot):
    # Move to the photo point of machine 1 and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the casting, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the vacuum gripper.
    control_device(robot, "vacuum_gripper", "on", machine_1)
    # Move to the place point of machine 2 and release the vacuum gripper.
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "vacuum_gripper", "off", machine_2)
    # Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_2(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport_2(workpiece, machine_1, machine_2, robot)


def operation7(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation8(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation9(operation_type, workpiece, machine_1, machine_2, robot):
    transport_2(workpiece, machine_1, machine_2, robot)


operation1("Transport", "Casting 1", "Infeed conveyor", "Polishing cell", "Loader")
operation2("Polish", "Casting 1", "Polishing cell", None, "Polisher")
operation3("Transport", "Casting 1", "Polishing cell", "Finished parts bin", "Unloader")
operation4("Transport", "Casting 2", "Infeed conveyor", "Polishing cell", "Loader")
operation5("Polish", "Casting 2", "Polishing cell", None, "Polisher")
operation6("Transport", "Casting 2", "Polishing cell", "Finished parts bin", "Unloader")
operation7("Transport", "Casting 3", "Infeed conveyor", "Polishing cell", "Loader")
operation8("Polish", "Casting 3", "Polishing cell", None, "Polisher")
operation9("Transport", "Casting 3", "Polishing cell", "Finished parts bin", "Unloader")
