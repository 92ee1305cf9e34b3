<?xml version="1.0"?>
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Calculate><Name>a</Name><Expression>@"left"</Expression></Calculate>
              <Calculate><Name>b</Name><Expression>true</Expression></Calculate>
              <Join><Name>join</Name><Messages><Message><Name>Left</Name></Message><Message><Name>Right</Name></Message></Messages></Join>
              <Calculate><Name>both</Name><Expression>Left + " " + (string)Right</Expression></Calculate>
            </Nodes>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.a.sink</To></Connection>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.b.sink</To></Connection>
              <Connection><From>program.activity.Start.a.source</From><To>program.activity.Start.join.Left.sink</To></Connection>
              <Connection><From>program.activity.Start.b.source</From><To>program.activity.Start.join.Right.sink</To></Connection>
              <Connection><From>program.activity.Start.join.source</From><To>program.activity.Start.both.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
</ViewModel>
