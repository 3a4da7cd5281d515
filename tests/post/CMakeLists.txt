# placeholder until the post tests land
