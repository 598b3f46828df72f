# Broken copy of single_robot_polish_bevel/program.py (see cases.json). The one mistake:
# plans the path home at the picking point, then moves to the place point and follows
# the old path: it starts where the robot no longer is.
# Expected: a skill error in move_by_path during O1 at the line marked '<- error'.


def transport(workpiece_name, machine_1, machine_2, robot):
    # Photograph machine 1 with the handheld camera ("camera" at the Photo_Point).
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    # Grasp it with the vacuum gripper at its picking point.
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    control_device(robot, "vacuum_gripper", "on", machine_1)
    home_path = motion_plan(robot, "home")
    # Place it at the Place_Point of machine 2, then return home.
    place_point = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point)
    move_by_path(robot, place_path)
    control_device(robot, "vacuum_gripper", "off", machine_2)
    move_by_path(robot, home_path)  # <- error


def polish(workpiece_name, machine_1, robot):
    # The handheld camera asked for by name, from the Photo_Point.
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    image = control_device(robot, "handheld_camera", "on", machine_1)
    boundary = detect_boundary(image, workpiece_name)
    trajectory = compute_trajectory(robot, boundary)
    start_path = motion_plan(robot, trajectory)
    move_by_path(robot, start_path)
    control_device(robot, "polishing_tool", "on", machine_1)
    polish_along(robot, trajectory)
    control_device(robot, "polishing_tool", "off", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def bevel(workpiece_name, machine_1, robot):
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    image = control_device(robot, "handheld_camera", "on", machine_1)
    edge = detect_bevel_edge(image, workpiece_name)
    edge_path = motion_plan(robot, edge)
    move_by_path(robot, edge_path)
    control_device(robot, "beveling_tool", "on", machine_1)
    bevel_along_edge(robot, edge)
    control_device(robot, "beveling_tool", "off", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    polish(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    bevel(workpiece, machine_1, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot)


operation1("Transport", "W1", "Pallet", "Polishing table", "Robot 1")
operation2("Polish", "W1", "Polishing table", None, "Robot 1")
operation3("Transport", "W1", "Polishing table", "Beveling station", "Robot 1")
operation4("Bevel", "W1", "Beveling station", None, "Robot 1")
operation5("Transport", "W1", "Beveling station", "Belt", "Robot 1")
