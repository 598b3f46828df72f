# Program for the single-robot valve body polishing cell: function calls P_C, wrapper
# functions P_W and execution functions P_E. Robot 1 carries a magnetic gripper and a
# polishing tool but no handheld camera, so it photographs the roller conveyor and the
# polishing table with the cameras mounted over them.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Photograph machine 1 with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the valve body, compute its picking point and move there.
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


def polish_1(workpiece_name, machine_1, robot):
    # Photograph the polishing table with the camera mounted over it.
    image = control_device(robot, "camera", "on", machine_1)
    # Detect the valve body's boundary, convert it to a polishing trajectory and move to its start.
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


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    polish_1(workpiece, machine_1, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


operation1("Transport", "V1", "Roller conveyor", "Polishing table", "Robot 1")
operation2("Polish", "V1", "Polishing table", None, "Robot 1")
operation3("Transport", "V1", "Polishing table", "Finished goods pallet", "Robot 1")
operation4("Transport", "V2", "Roller conveyor", "Polishing table", "Robot 1")
operation5("Polish", "V2", "Polishing table", None, "Robot 1")
operation6("Transport", "V2", "Polishing table", "Finished goods pallet", "Robot 1")
