# placeholder until the post library lands
