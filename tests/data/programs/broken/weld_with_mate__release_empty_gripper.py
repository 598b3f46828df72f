# Broken copy of weld_with_mate/program.py (see cases.json). The one mistake:
# never switches the gripper on, then switches it off at the place point.
# Expected: a skill error in control_device during O1 at the line marked '<- error'.


def transport(workpiece_name, machine_1, machine_2, robot):
    photo_point = convert_to_robot(robot, machine_1["Points"]["Photo_Point"])
    photo_path = motion_plan(robot, photo_point)
    move_by_path(robot, photo_path)
    image = control_device(robot, "camera", "on", machine_1)
    workpiece = detect_object(image, workpiece_name)
    picking_point = compute_picking(robot, workpiece)
    picking_path = motion_plan(robot, picking_point)
    move_by_path(robot, picking_path)
    place_point = convert_to_robot(robot, machine_2["Points"]["Place_Point"])
    place_path = motion_plan(robot, place_point)
    move_by_path(robot, place_path)
    control_device(robot, "magnetic_gripper", "off", machine_2)  # <- error
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def weld(workpiece_name, machine_1, robot):
    # Mounted camera: photograph from home, no move.
    image = control_device(robot, "camera", "on", machine_1)
    seam = detect_weld_seam(image, workpiece_name)
    seam_path = motion_plan(robot, seam)
    move_by_path(robot, seam_path)
    control_device(robot, "welding_gun", "on", machine_1)
    weld_along_seam(robot, seam)
    control_device(robot, "welding_gun", "off", machine_1)
    home_path = motion_plan(robot, "home")
    move_by_path(robot, home_path)


def operation1(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot)


def operation2(operation_type, workpiece, machine_1, machine_2, robot):
    transport(workpiece, machine_1, machine_2, robot)


def operation3(operation_type, workpiece, machine_1, machine_2, robot):
    weld(workpiece, machine_1, robot)


def operation4(operation_type, workpiece, machine_1, machine_2, robot):
    weld(workpiece, machine_1, robot)


operation1("Transport", "W2", "Pallet", "Welding table", "Robot 1")
operation2("Transport", "W1", "Pallet", "Welding table", "Robot 1")
operation3("Weld", "W1", "Welding table", None, "Robot 2")
operation4("Weld", "W3", "Welding jig", None, "Robot 2")
