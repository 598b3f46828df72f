# Program for polish_capacity_one: Robot 1 (vacuum gripper) loads W1 and W2 from the
# pallet onto a polishing table that holds one workpiece, Robot 2 (polishing tool,
# handheld camera) polishes them, Robot 3 (magnetic gripper) unloads them onto the belt.
# Robots 1 and 3 carry no camera and use the cameras mounted over the pallet and the
# table; Robot 2 photographs the table with its handheld camera from the Photo_Point.


def transport(workpiece_name, machine_1, machine_2, robot, gripper):
    # Mounted camera: photograph from where the robot is, no move.
    image = control_device(robot, "camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    control_device(robot, gripper, "on", machine_1)
    place_point = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point)
    move_by_path(robot, place_path)
    control_device(robot, gripper, "off", machine_2)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def polish(workpiece_name, machine_1, robot):
    # "camera" at the Photo_Point uses the handheld camera, although the table has one too.
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    boundary = detect_boundary(image, workpiece_name)
    trajectory = compute_trajectory(robot, boundary)
    start_path = motion_plan(robot, trajectory)
    move_by_path(robot, start_path)
    control_device(robot, "polishing_tool", "on", machine_1)
    polish_along(robot, trajectory)
    control_device(robot, "polishing_tool", "off", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot, "vacuum_gripper")


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    polish(workpiece, machine_1, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot, "magnetic_gripper")


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot, "vacuum_gripper")


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    polish(workpiece, machine_1, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot, "magnetic_gripper")


operation1("Transport", "W1", "Pallet", "Polishing table", "Robot 1")
operation2("Polish", "W1", "Polishing table", None, "Robot 2")
operation3("Transport", "W1", "Polishing table", "Belt", "Robot 3")
operation4("Transport", "W2", "Pallet", "Polishing table", "Robot 1")
operation5("Polish", "W2", "Polishing table", None, "Robot 2")
operation6("Transport", "W2", "Polishing table", "Belt", "Robot 3")
