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
              <Calculate><Name>data</Name><Expression>3</Expression></Calculate>
              <Invoke><Name>call</Name><Peer>program.count.Counter</Peer><Action>program.count.Down</Action></Invoke>
            </Nodes>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.data.sink</To></Connection>
              <Connection><From>program.activity.Start.data.source</From><To>program.activity.Start.call.in</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
      <Activity>
        <Name>count</Name>
        <IsRoot>false</IsRoot>
        <Instances><ActivityInstance><Name>Counter</Name></ActivityInstance></Instances>
        <Actions>
          <Action>
            <Name>Down</Name>
            <IsStartHandler>false</IsStartHandler>
            <RequestTypeDefinition><Name>tuple</Name><Fields><Field><Name>N</Name><Type><ClrType><Name>System.Int32</Name></ClrType></Type></Field></Fields></RequestTypeDefinition>
            <Nodes>
              <Choice><Name>more</Name><Conditions><Condition><Name>yes</Name><Test>N &gt; 0</Test></Condition></Conditions></Choice>
              <Calculate><Name>less</Name><Expression>N - 1</Expression></Calculate>
              <Invoke><Name>again</Name><Peer>program.count.Counter</Peer><Action>program.count.Down</Action></Invoke>
            </Nodes>
            <Connections>
              <Connection><From>program.count.Down.request</From><To>program.count.Down.more.sink</To></Connection>
              <Connection><From>program.count.Down.more.yes.source</From><To>program.count.Down.less.sink</To></Connection>
              <Connection><From>program.count.Down.less.source</From><To>program.count.Down.again.in</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
</ViewModel>
