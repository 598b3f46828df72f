# Program for the gearbox cover screwing cell: function calls P_C, wrapper functions P_W
# and execution functions P_E. The handling robot carries a magnetic gripper and a
# handheld camera; the screwing robot has no camera and uses the cameras mounted over
# the assembly fixtures. Each cover is assembled onto its housing (the scene's
# assemble_onto), which the handling robot places in the fixture first.


def transport_1(workpiece_name, machine_1, machine_2, robot):
    # Move to the photo point of machine 1 and photograph it with the handheld camera.
    photo_point_robot = convert_to_robot(robot, machine_1['Points']['Photo_Point'])
    photo_path = motion_plan(robot, photo_point_robot)
    move_by_path(robot, photo_path)
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the part, compute its picking point and move there.
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    # Grasp it with the magnetic gripper.
    control_device(robot, 'magnetic_gripper', 'on', machine_1)
    # Move to the place point of machine 2 and release the magnetic gripper.
    place_point_robot = convert_to_robot(robot, machine_2['Points']['Place_Point'])
    place_path = motion_plan(robot, place_point_robot)
    move_by_path(robot, place_path)
    control_device(robot, 'magnetic_gripper', 'off', machine_2)
    # Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def assemble_1(workpiece_name, machine_1, robot):
    # Photograph the fixture with the camera mounted over it.
    image = control_device(robot, 'camera', 'on', machine_1)
    # Detect the cover, compute its assembly pose on the housing and move there.
    part = detect_object(image, workpiece_name)
    pose = compute_assembly_pose(robot, part)
    pose_path = motion_plan(robot, pose)
    move_by_path(robot, pose_path)
    # Screw the cover on with the screwdriver.
    control_device(robot, 'screwdriver', 'on', machine_1)
    insert_part(robot, pose)
    control_device(robot, 'screwdriver', 'off', machine_1)
    # Return home.
    home_path = motion_plan(robot, 'home')
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    assemble_1(workpiece, machine_1, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation5(operation_type, workpiece, machine_1, machine_2, robot):
    transport_1(workpiece, machine_1, machine_2, robot)


def operation6(operation_type, workpiece, machine_1, machine_2, robot):
    assemble_1(workpiece, machine_1, robot)


operation1("Transport", "Housing 1", "Housing pallet", "Assembly fixture 1", "Handling robot")
operation2("Transport", "Cover 1", "Cover conveyor", "Assembly fixture 1", "Handling robot")
operation3("Assemble", "Cover 1", "Assembly fixture 1", None, "Screwing robot")
operation4("Transport", "Housing 2", "Housing pallet", "Assembly fixture 2", "Handling robot")
operation5("Transport", "Cover 2", "Cover conveyor", "Assembly fixture 2", "Handling robot")
operation6("Assemble", "Cover 2", "Assembly fixture 2", None, "Screwing robot")
