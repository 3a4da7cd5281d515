# placeholder until the render library lands
