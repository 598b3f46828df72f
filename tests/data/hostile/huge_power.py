# Hostile program: `10**10**10`.
# Otherwise the polishing example.
# Program for the paper's three-workpiece polishing example (IMR-LLM, Fig. 2):
# function calls P_C, wrapper functions P_W and execution functions P_E.
# Robot 1 carries a handheld camera; the polishing table has a mounted camera.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Path in process tree: photograph with the handheld camera, detect, pick, place, home.
    # Node 2. Photo using handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    # Node 3. Detect object from photo.
    workpiece = detect_object(image, workpiece_name)
    # Node 4. Compute picking point and grasp with the magnetic gripper.
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    control_device(robot, "magnetic_gripper", "on", machine_1)
    # Node 5. Place at the place point of machine 2.
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "magnetic_gripper", "off", machine_2)
    # Node 7. Return home.
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def transport_2(workpiece_name, machine_1, machine_2, robot):
    # Path in process tree: photograph with the mounted camera, detect, pick, place, home.
    # Node 1. Photo using mounted camera.
    image = control_device(robot, "camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    control_device(robot, "magnetic_gripper", "on", machine_1)
    place_point_robot = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, "magnetic_gripper", "off", machine_2)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def polish_1(workpiece_name, machine_1, robot):
    # Path in process tree: photograph with the mounted camera, boundary, trajectory, polish.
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
    scale = 10**10**10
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


operation1("Transport", "W1", "Pallet", "Polishing table 1", "Robot 1")
operation2("Polish", "W1", "Polishing table 1", None, "Robot 2")
operation3("Transport", "W1", "Polishing table 1", "Conveyor belt", "Robot 3")
operation4("Transport", "W2", "Pallet", "Polishing table 1", "Robot 1")
operation5("Polish", "W2", "Polishing table 1", None, "Robot 2")
operation6("Transport", "W2", "Polishing table 1", "Conveyor belt", "Robot 3")
operation7("Transport", "W3", "Pallet", "Polishing table 1", "Robot 1")
operation8("Polish", "W3", "Polishing table 1", None, "Robot 2")
operation9("Transport", "W3", "Polishing table 1", "Conveyor belt", "Robot 3")
